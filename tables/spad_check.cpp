// SPAD checker: GMAT's SPADFileReader rules re-implemented independently of parse_spad, collecting every violation.
#include "tables/spad_check.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string_view>

#include "tables/input_error.hpp"
#include "tables/table_data.hpp"
#include "tables/text_io.hpp"

namespace facetray {
namespace {

using text::starts_with;
using text::trim;

constexpr size_t kMaxReports = 100;  // a binary or badly shifted file would otherwise give one report per line

struct Entry {
  int line = 0;
  std::optional<long long> id;
  std::optional<std::string> name, method;
  std::optional<double> minimum, maximum, step;
};

class Checker {
 public:
  Checker(const std::filesystem::path& path, std::string_view bytes) : path_(path) {
    lines_ = text::split_lines(bytes, &unterminated_);
  }

  std::vector<std::string> run() {
    const bool unterminated = unterminated_;
    size_t k = 0;
    auto skip_blank = [&] {
      while (k < lines_.size() && trim(lines_[k]).empty()) ++k;
      return k < lines_.size();
    };
    if (!skip_blank()) {
      report(0, "empty file");
      return done();
    }
    if (unterminated) report(last(), "the file does not end with an end of line (truncated?)");
    for (size_t n = 0; n < lines_.size(); ++n)
      for (unsigned char c : lines_[n])
        if ((c < 0x20 && c != '\t') || c > 0x7e) {
          report(static_cast<int>(n) + 1, "non-ASCII or control character (corrupt or binary file?)");
          break;
        }
    k = header(k);
    if (k >= lines_.size()) return done();
    k = motion_block(k);
    // GMAT: the first non-blank line after END must start with "Record ".
    if (!skip_blank()) {
      report(last(), "missing 'Record count : N' after the END line (file ends)");
      return done();
    }
    record_count(k);
    if (text::trim(lines_[k]).substr(0, 7) == "Record ") ++k;
    if (!skip_blank() || !starts_with(trim(lines_[k]), "Azimuth")) {
      report(k < lines_.size() ? static_cast<int>(k) + 1 : last(),
             "missing the column title line starting with 'Azimuth'");
      return done();
    }
    titles(k);
    ++k;
    if (!skip_blank()) {
      report(last(), "missing the units line (file ends)");
      return done();
    }
    units(k);
    ++k;
    if (!skip_blank() || !dashed(trim(lines_[k]))) {
      report(k < lines_.size() ? static_cast<int>(k) + 1 : last(), "missing the dashed line after the units line");
      if (k >= lines_.size()) return done();
    } else {
      ++k;
    }
    rows(k);
    return done();
  }

 private:
  void report(int line, const std::string& msg) {
    ++count_;
    if (out_.size() < kMaxReports) out_.push_back(located(path_, line, msg));
  }
  std::vector<std::string> done() {
    if (count_ > out_.size())
      out_.push_back(located(path_, 0, "... and " + std::to_string(count_ - out_.size()) + " more problems"));
    return out_;
  }
  int last() const { return static_cast<int>(lines_.size()); }
  static bool dashed(std::string_view t) {
    return t.find("--") != std::string_view::npos && t.find_first_not_of("- \t") == std::string_view::npos;
  }
  // Stricter than GMAT: exactly one ':' with a non-blank key and value.
  static std::optional<std::pair<std::string, std::string>> pair_of(std::string_view t) {
    const size_t c = t.find(':');
    if (c == std::string_view::npos || t.find(':', c + 1) != std::string_view::npos) return std::nullopt;
    const auto key = trim(t.substr(0, c)), value = trim(t.substr(c + 1));
    if (key.empty() || value.empty()) return std::nullopt;
    return std::make_pair(std::string(key), std::string(value));
  }

  size_t header(size_t k) {
    int type_lines = 0;
    for (; k < lines_.size(); ++k) {
      const auto t = trim(lines_[k]);
      const int ln = static_cast<int>(k) + 1;
      if (t.empty() || starts_with(t, "Current")) continue;
      if (starts_with(t, "Motion")) break;
      if (starts_with(t, "Azimuth") || starts_with(t, "Record")) {
        report(ln, "'" + std::string(t.substr(0, 12)) + "...' in the header, before the Motion block");
        continue;
      }
      const auto kv = pair_of(t);
      if (!kv) {
        report(ln, "header line is not 'key : value' (exactly one ':')");
        continue;
      }
      if (kv->first == "Analysis Type") {
        ++type_lines;
        if (kv->second != "Area") report(ln, "Analysis Type is '" + kv->second + "'; GMAT requires 'Area'");
      } else if (kv->first == "Pressure" && !text::parse_double(kv->second)) {
        report(ln, "Pressure '" + kv->second + "' is not a number");
      }
    }
    if (type_lines == 0)
      report(k < lines_.size() ? static_cast<int>(k) + 1 : last(), "no 'Analysis Type : Area' header line");
    if (type_lines > 1) report(0, "'Analysis Type' appears " + std::to_string(type_lines) + " times");
    if (k >= lines_.size()) report(last(), "no Motion block (file ends in the header)");
    return k;
  }

  size_t motion_block(size_t k) {
    std::vector<Entry> es;
    bool ended = false;
    for (; k < lines_.size(); ++k) {
      const auto t = trim(lines_[k]);
      const int ln = static_cast<int>(k) + 1;
      if (t.empty()) continue;
      if (t.find("END") != std::string_view::npos) {
        if (t != ": END" && t != "END" && t != ":END")
          report(ln, "line contains 'END', so GMAT ends the Motion block here; write END on a line of its own");
        ended = true;
        ++k;
        break;
      }
      if (starts_with(t, "Azimuth")) break;
      const auto kv = pair_of(t);
      if (!kv) {
        report(ln, "Motion block line is not 'key : value' (exactly one ':')");
        continue;
      }
      const auto& [key, value] = *kv;
      if (key == "Motion") {
        es.push_back({ln, text::parse_int(value), {}, {}, {}, {}, {}});
        if (!es.back().id || (*es.back().id != 1 && *es.back().id != 2))
          report(ln, "Motion '" + value + "'; GMAT allows only 1 or 2");
        continue;
      }
      if (es.empty()) {
        report(ln, "'" + key + "' before any 'Motion' line");
        continue;
      }
      Entry& e = es.back();
      auto set_text = [&](std::optional<std::string>& f) {
        if (f) report(ln, "duplicate '" + key + "' in Motion " + std::to_string(es.size()));
        f = value;
      };
      auto set_number = [&](std::optional<double>& f) {
        if (f) report(ln, "duplicate '" + key + "' in Motion " + std::to_string(es.size()));
        f = text::parse_double(value);
        if (!f) {
          report(ln, key + " '" + value + "' is not a number");
          f = std::nan("");
        }
      };
      if (key == "Name")
        set_text(e.name);
      else if (key == "Method")
        set_text(e.method);
      else if (key == "Minimum")
        set_number(e.minimum);
      else if (key == "Maximum")
        set_number(e.maximum);
      else if (key == "Step")
        set_number(e.step);
      else if (key == "Record count")
        report(ln, "'Record count' before the END line");
      else
        report(ln, "unknown Motion field '" + key + "'; GMAT rejects it");
    }
    const int end_ln = std::min(static_cast<int>(k), last());
    if (!ended) report(end_ln, "no END line closing the Motion block");
    if (es.size() != 2)
      report(es.empty() ? end_ln : es.front().line,
             std::to_string(es.size()) + " Motion entries; GMAT needs exactly two (Azimuth, then Elevation)");
    const char* names[] = {"Azimuth", "Elevation"};
    const double lo[] = {-180.0, -90.0}, hi[] = {180.0, 90.0}, range[] = {360.0, 180.0};
    for (size_t m = 0; m < es.size() && m < 2; ++m) {
      const Entry& e = es[m];
      const std::string what = "Motion entry " + std::to_string(m + 1);
      if (e.id && *e.id != static_cast<long long>(m + 1))
        report(e.line, what + " is numbered " + std::to_string(*e.id));
      if (e.name != names[m]) report(e.line, what + " must be Name : " + names[m]);
      if (e.method != "Step") report(e.line, what + " must have Method : Step");
      if (!e.minimum || !e.maximum || !e.step) report(e.line, what + " lacks Minimum, Maximum or Step");
      if (e.minimum && e.minimum != lo[m]) report(e.line, what + " Minimum must be exactly " + text::shortest(lo[m]));
      if (e.maximum && e.maximum != hi[m]) report(e.line, what + " Maximum must be exactly " + text::shortest(hi[m]));
      if (e.step) {
        const double s = *e.step, n = range[m] / s;
        if (!(s > 0.0))
          report(e.line, what + " Step must be positive");
        else if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
          report(e.line, what + " Step " + text::shortest(s) + " does not divide " + text::shortest(range[m]));
        else if (s < kMinGridStepDeg)
          report(e.line, what + " Step below facetray's minimum " + text::shortest(kMinGridStepDeg) + " deg");
        else
          steps_[m] = s;
      }
    }
    return k;
  }

  size_t expected() const {
    if (!steps_[0] || !steps_[1]) return 0;
    return static_cast<size_t>(std::lround(360.0 / *steps_[0]) + 1) *
           static_cast<size_t>(std::lround(180.0 / *steps_[1]) + 1);
  }

  void record_count(size_t k) {
    const auto t = trim(lines_[k]);
    const int ln = static_cast<int>(k) + 1;
    if (!starts_with(t, "Record ")) {
      report(ln, "the line after END must be 'Record count : N'");
      return;
    }
    const auto kv = pair_of(t);
    const auto n = kv ? text::parse_int(kv->second) : std::nullopt;
    if (!kv || kv->first != "Record count" || !n || *n <= 0) {
      report(ln, "expected 'Record count : N' with a positive integer N");
      return;
    }
    declared_ = *n;
    if (expected() && *n != static_cast<long long>(expected()))
      report(ln, "Record count " + std::to_string(*n) +
                     " but the grid needs (360/daz + 1)(180/del + 1) = " + std::to_string(expected()));
  }

  // Forces first, then any torques: a reader maps torque columns by their offset from Force(X).
  void titles(size_t k) {
    const auto tok = text::split_ws(trim(lines_[k]));
    auto col = [&](std::string_view name) -> long {
      const auto it = std::find(tok.begin(), tok.end(), name);
      return it == tok.end() ? -1 : static_cast<long>(it - tok.begin());
    };
    const long fz = std::max({col("Force(X)"), col("Force(Y)"), col("Force(Z)")});
    for (const char* t : {"Torque(X)", "Torque(Y)", "Torque(Z)"})
      if (col(t) >= 0 && col(t) < fz)
        report(static_cast<int>(k) + 1, std::string("column title ") + t + " comes before the Force columns; "
               "the torques must follow Force(X) Force(Y) Force(Z)");
  }

  void units(size_t k) {
    const auto tok = text::split_ws(trim(lines_[k]));
    const int ln = static_cast<int>(k) + 1;
    const std::set<std::string_view> area = {"mm^2", "m^2", "cm^2", "in^2", "ft^2"};
    if (tok.size() < 5 || tok[0] != "degrees" || tok[1] != "degrees") {
      report(ln, "units line must start 'degrees degrees' followed by three area units");
    } else {
      for (int a = 2; a < 5; ++a)
        if (!area.count(tok[a]))
          report(ln, "area unit '" + std::string(tok[a]) + "'; GMAT accepts mm^2 m^2 cm^2 in^2 ft^2");
    }
    columns_ = tok.size();
  }

  void rows(size_t k) {
    const size_t n_expected = expected();
    const int n_el = steps_[0] && steps_[1] ? static_cast<int>(std::lround(180.0 / *steps_[1])) + 1 : 0;
    size_t row = 0, seen = 0;
    for (; k < lines_.size(); ++k) {
      const auto t = trim(lines_[k]);
      const int ln = static_cast<int>(k) + 1;
      if (t.empty() || dashed(t)) continue;
      ++seen;
      const auto tok = text::split_ws(t);
      if (tok.size() != columns_)
        report(ln, std::to_string(tok.size()) + " fields; the units line has " + std::to_string(columns_));
      bool numeric = tok.size() >= 5;
      for (size_t c = 0; c < tok.size(); ++c)
        if (!text::parse_double(tok[c])) {
          report(ln, "field " + std::to_string(c + 1) + " '" + std::string(tok[c]) + "' is not a finite number");
          numeric = false;
        }
      if (!numeric || !n_el) {
        ++row;
        continue;
      }
      const double az = *text::parse_double(tok[0]), el = *text::parse_double(tok[1]);
      const double ea = -180.0 + static_cast<double>(row / n_el) * *steps_[0];
      const double ee = -90.0 + static_cast<double>(row % n_el) * *steps_[1];
      if (std::abs(az - ea) > *steps_[0] / 1e3 || std::abs(el - ee) > *steps_[1] / 1e3) {
        report(ln, "record " + std::to_string(row + 1) + " is at az " + std::string(tok[0]) + " el " +
                       std::string(tok[1]) + "; expected az " + text::shortest(ea) + " el " + text::shortest(ee) +
                       " (azimuth-major, elevation fastest, ascending, no gaps)");
        // Re-synchronise on the node this row sits at, so one gap is one report, not one per later row.
        const double fi = (az + 180.0) / *steps_[0], fj = (el + 90.0) / *steps_[1];
        if (std::abs(fi - std::round(fi)) < 1e-3 && std::abs(fj - std::round(fj)) < 1e-3 && fj >= 0 && fi >= 0 &&
            std::lround(fj) < n_el)
          row = static_cast<size_t>(std::lround(fi)) * n_el + static_cast<size_t>(std::lround(fj));
      }
      ++row;
    }
    if (declared_ && seen != static_cast<size_t>(*declared_))
      report(last(), std::to_string(seen) + " data rows but Record count is " + std::to_string(*declared_));
    else if (n_expected && seen != n_expected)
      report(last(), std::to_string(seen) + " data rows; the grid needs " + std::to_string(n_expected));
  }

  std::filesystem::path path_;
  std::vector<std::string> lines_;
  std::vector<std::string> out_;
  size_t count_ = 0;
  std::optional<double> steps_[2];
  std::optional<long long> declared_;
  size_t columns_ = 0;
  bool unterminated_ = false;
};

}  // namespace

std::vector<std::string> check_spad(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = text::read_file(path);
  } catch (const InputError& e) {
    return {e.what()};
  }
  return Checker(path, bytes).run();
}

std::vector<std::string> check_spad_text(std::string_view bytes, const std::filesystem::path& name) {
  return Checker(name, bytes).run();
}

}  // namespace facetray
