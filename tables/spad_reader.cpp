// SPAD (.spo) reader: GMAT's SPADFileReader rules (docs/spad-and-csv.md), one InputError "file:line" per violation.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "tables/input_error.hpp"
#include "tables/spad_io.hpp"
#include "tables/text_io.hpp"

namespace facetray {
namespace {

using text::starts_with;
using text::trim;

// GMAT's "keyword : value" split: ':'-separated, empty pieces dropped, exactly two non-blank pieces.
std::optional<std::pair<std::string, std::string>> key_value(std::string_view line) {
  std::vector<std::string_view> parts;
  for (auto p : text::split(line, ':'))
    if (!trim(p).empty()) parts.push_back(trim(p));
  if (parts.size() != 2) return std::nullopt;
  return std::make_pair(std::string(parts[0]), std::string(parts[1]));
}

// GMAT's IsDashedLine: only '-' and blanks, with at least one "--".
bool is_dashed(std::string_view line) {
  return line.find("--") != std::string_view::npos && line.find_first_not_of("- \t\r") == std::string_view::npos;
}

// Area units GMAT converts to m^2 (SPADFileReader::ParseFile); torque units are the matching cubes.
std::optional<double> area_unit(std::string_view u) {
  if (u == "m^2") return 1.0;
  if (u == "mm^2") return 1.0e-6;
  if (u == "cm^2") return 1.0e-4;
  if (u == "in^2") return 6.4516e-4;
  if (u == "ft^2") return 9.290304e-2;
  return std::nullopt;
}
std::optional<double> torque_unit(std::string_view u) {
  if (u == "m^3") return 1.0;
  if (u == "mm^3") return 1.0e-9;
  if (u == "cm^3") return 1.0e-6;
  if (u == "in^3") return 0.0254 * 0.0254 * 0.0254;
  if (u == "ft^3") return 0.3048 * 0.3048 * 0.3048;
  return std::nullopt;
}

// "(x, y, z)" as written by SPAD; nullopt if it is anything else.
std::optional<Eigen::Vector3d> parse_triplet(std::string_view v) {
  v = trim(v);
  if (v.size() < 2 || v.front() != '(' || v.back() != ')') return std::nullopt;
  const auto parts = text::split(v.substr(1, v.size() - 2), ',');
  if (parts.size() != 3) return std::nullopt;
  Eigen::Vector3d out;
  for (int a = 0; a < 3; ++a) {
    const auto x = text::parse_double(parts[a]);
    if (!x) return std::nullopt;
    out[a] = *x;
  }
  return out;
}

struct Motion {
  int line = 0;
  long long id = 0;
  std::string name, method;
  std::optional<double> minimum, maximum, step;
};

class Parser {
 public:
  Parser(const std::filesystem::path& path, std::string_view bytes)
      : path_(path), lines_(text::split_lines(bytes, &unterminated_)) {}

  SpadRecords run() {
    if (!next()) fail(0, "empty file: not a SPAD file");
    header();
    motions();
    record_count();
    data_header();
    rows();
    return std::move(r_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& msg) const { throw InputError(located(path_, line, msg)); }
  int line_no() const { return static_cast<int>(k_) + 1; }
  int last_line() const { return static_cast<int>(lines_.size()); }
  std::string_view cur() const { return trim(lines_[k_]); }
  // Advances to the next non-blank line; false at end of file.
  bool next() {
    while (k_ < lines_.size() && trim(lines_[k_]).empty()) ++k_;
    return k_ < lines_.size();
  }
  std::pair<std::string, std::string> kv_or_fail() const {
    auto kv = key_value(cur());
    if (!kv) fail(line_no(), "expected 'key : value', got '" + std::string(cur()) + "'");
    return *kv;
  }
  double number_or_fail(const std::string& key, const std::string& value) const {
    const auto v = text::parse_double(value);
    if (!v) fail(line_no(), "key '" + key + "': '" + value + "' is not a finite number");
    return *v;
  }

  void header() {
    bool have_type = false;
    for (;; ++k_) {
      if (!next()) fail(last_line(), "file ends in the header, before any 'Motion' line (truncated?)");
      const auto t = cur();
      if (starts_with(t, "Motion")) break;
      if (starts_with(t, "Azimuth")) fail(line_no(), "data block before the Motion block");
      if (starts_with(t, "Current")) continue;  // GMAT skips "Current time": its value holds ':'
      auto [key, value] = kv_or_fail();
      if (key == "Analysis Type") {
        if (value != "Area") fail(line_no(), "key 'Analysis Type': '" + value + "'; GMAT reads only 'Area' files");
        have_type = true;
      } else if (key == "Pressure") {
        number_or_fail(key, value);
      } else if (key == "Center of Mass") {
        r_.center_of_mass = parse_triplet(value);
      }
      r_.header[key] = value;
    }
    if (!have_type) fail(line_no(), "the header has no 'Analysis Type : Area' line");
  }

  void motions() {
    std::vector<Motion> ms;
    for (;; ++k_) {
      if (!next()) fail(last_line(), "file ends in the Motion block, before the END line (truncated?)");
      if (cur().find("END") != std::string_view::npos) break;  // GMAT: any Motion-block line containing END
      auto [key, value] = kv_or_fail();
      if (key == "Motion") {
        const auto id = text::parse_int(value);
        if (!id || (*id != 1 && *id != 2)) fail(line_no(), "key 'Motion': '" + value + "'; expected 1 or 2");
        ms.push_back({line_no(), *id, "", "", {}, {}, {}});
      } else if (key == "Name") {
        ms.back().name = value;
      } else if (key == "Method") {
        if (value != "Step") fail(line_no(), "key 'Method': '" + value + "'; GMAT accepts only 'Step'");
        ms.back().method = value;
      } else if (key == "Minimum") {
        ms.back().minimum = number_or_fail(key, value);
      } else if (key == "Maximum") {
        ms.back().maximum = number_or_fail(key, value);
      } else if (key == "Step") {
        ms.back().step = number_or_fail(key, value);
        if (!(*ms.back().step > 0.0)) fail(line_no(), "key 'Step': must be positive");
      } else if (key == "Record count") {
        fail(line_no(), "'Record count' inside the Motion block; it must follow the END line");
      } else {
        fail(line_no(), "unknown Motion field '" + key + "' (GMAT rejects it)");
      }
    }
    const int end_line = line_no();
    ++k_;
    if (ms.size() != 2)
      fail(ms.size() > 2 ? ms[2].line : end_line,
           "the Motion block has " + std::to_string(ms.size()) +
               " entries; GMAT needs exactly two: Azimuth (1) then Elevation (2)");
    const char* names[] = {"Azimuth", "Elevation"};
    const double lo[] = {-180.0, -90.0}, hi[] = {180.0, 90.0};
    for (int m = 0; m < 2; ++m) {
      const Motion& e = ms[m];
      const std::string what = "Motion " + std::to_string(m + 1) + " (" + names[m] + ")";
      if (e.id != m + 1 || e.name != names[m])
        fail(e.line, "Motion entry " + std::to_string(m + 1) + " must be 'Motion : " + std::to_string(m + 1) +
                         "' with 'Name : " + names[m] + "' (got " + std::to_string(e.id) + ", '" + e.name + "')");
      if (e.method.empty()) fail(e.line, what + ": no 'Method : Step' line");
      if (!e.minimum || !e.maximum || !e.step) fail(e.line, what + ": needs Minimum, Maximum and Step");
      if (*e.minimum != lo[m] || *e.maximum != hi[m])
        fail(e.line, what + ": range " + text::shortest(*e.minimum) + ".." + text::shortest(*e.maximum) +
                         "; GMAT requires exactly " + text::shortest(lo[m]) + ".." + text::shortest(hi[m]));
    }
    r_.grid.az_step_deg = *ms[0].step;
    r_.grid.el_step_deg = *ms[1].step;
    if (!r_.grid.valid())
      fail(ms[0].line, "Step " + text::shortest(r_.grid.az_step_deg) + " / " + text::shortest(r_.grid.el_step_deg) +
                           " does not divide 360 / 180 deg, so the end points cannot both be records");
    if (r_.grid.az_step_deg < kMinGridStepDeg || r_.grid.el_step_deg < kMinGridStepDeg)
      fail(ms[0].line, "Step below the supported minimum of " + text::shortest(kMinGridStepDeg) + " deg");
  }

  void record_count() {
    if (!next()) fail(last_line(), "file ends after END, before 'Record count' (truncated?)");
    if (!starts_with(cur(), "Record ")) fail(line_no(), "expected 'Record count : N' right after the END line");
    auto [key, value] = kv_or_fail();
    const auto n = text::parse_int(value);
    if (key != "Record count" || !n) fail(line_no(), "expected 'Record count : N' with an integer N");
    if (*n != static_cast<long long>(r_.grid.size()))
      fail(line_no(), "Record count " + value + " does not match the grid: (360/" +
                          text::shortest(r_.grid.az_step_deg) + " + 1)(180/" + text::shortest(r_.grid.el_step_deg) +
                          " + 1) = " + std::to_string(r_.grid.size()));
    ++k_;
  }

  void data_header() {
    if (!next()) fail(last_line(), "file ends before the data block (truncated?)");
    if (!starts_with(cur(), "Azimuth")) fail(line_no(), "expected the column title line, starting with 'Azimuth'");
    // Column of each named field: Force(X) is column 2; the az/el titles may be one token ("AzimuthElevatio").
    const auto title = text::split_ws(cur());
    auto col = [&](std::string_view name) -> int {
      for (size_t c = 0; c < title.size(); ++c)
        if (title[c] == name) return static_cast<int>(c);
      return -1;
    };
    const int fx = col("Force(X)");
    if (fx >= 0) {
      const int tx = col("Torque(X)"), ty = col("Torque(Y)"), tz = col("Torque(Z)");
      if (tx >= 0 && ty >= 0 && tz >= 0) {
        // Force(X..Z) fill the three columns after azimuth and elevation; a torque title among or before them
        // would point its column at the angles or the forces (GMAT's layout: forces, then torques).
        if (std::min({tx, ty, tz}) < fx + 3)
          fail(line_no(), "column titles: Torque(X), Torque(Y), Torque(Z) must come after Force(X) Force(Y) Force(Z)");
        torque_cols_ = {tx - fx + 2, ty - fx + 2, tz - fx + 2};
      }
    }
    ++k_;
    if (!next()) fail(last_line(), "file ends before the units line (truncated?)");
    const auto units = text::split_ws(cur());
    columns_ = units.size();
    if (units.size() < 5 || units[0] != "degrees" || units[1] != "degrees")
      fail(line_no(), "expected the units line 'degrees degrees <area unit> x3 ...'");
    for (int a = 0; a < 3; ++a) {
      const auto f = area_unit(units[2 + a]);
      if (!f) fail(line_no(), "area unit '" + std::string(units[2 + a]) + "'; GMAT accepts mm^2 m^2 cm^2 in^2 ft^2");
      area_scale_[a] = *f;
    }
    if (torque_cols_) {
      for (int a = 0; a < 3; ++a) {
        const int c = (*torque_cols_)[a];
        const auto f = c < static_cast<int>(units.size()) ? torque_unit(units[c]) : std::nullopt;
        if (!f)
          fail(line_no(), "Torque column " + std::to_string(c + 1) + ": unit missing or not mm^3 m^3 cm^3 in^3 ft^3");
        torque_scale_[a] = *f;
      }
    }
    ++k_;
    if (!next() || !is_dashed(cur())) fail(std::min(line_no(), last_line()), "expected a dashed line after the units");
    ++k_;
  }

  void rows() {
    const Grid& g = r_.grid;
    const size_t expected = g.size();
    const int n_el = g.n_el();
    int needed = 5;
    if (torque_cols_)
      for (int c : *torque_cols_) needed = std::max(needed, c + 1);
    // Never reserve more rows than the file has lines: a hostile header cannot make us allocate gigabytes.
    const size_t reserve = std::min(expected, lines_.size());
    r_.area.reserve(reserve);
    if (torque_cols_) r_.torque.reserve(reserve);
    int last = std::min(line_no(), last_line());
    for (; k_ < lines_.size(); ++k_) {
      const auto t = cur();
      if (t.empty() || is_dashed(t)) continue;
      last = line_no();
      if (r_.area.size() == expected) fail(line_no(), "more data rows than 'Record count' " + std::to_string(expected));
      const auto tok = text::split_ws(t);
      if (tok.size() != columns_ || static_cast<int>(tok.size()) < needed)
        fail(line_no(), "data row has " + std::to_string(tok.size()) + " fields; the units line has " +
                            std::to_string(columns_) + " (truncated or corrupt row?)");
      if (unterminated_ && k_ + 1 == lines_.size())
        fail(line_no(), "the last data row has no end of line (truncated file?)");
      auto field = [&](int c) {
        const auto v = text::parse_double(tok[c]);
        if (!v)
          fail(line_no(), "field " + std::to_string(c + 1) + " '" + std::string(tok[c]) + "' is not a finite number");
        return *v;
      };
      for (size_t c = 5; c < tok.size(); ++c) field(static_cast<int>(c));  // GMAT ignores them; corrupt all the same
      const int i = static_cast<int>(r_.area.size() / n_el), j = static_cast<int>(r_.area.size() % n_el);
      const double az = field(0), el = field(1);
      // GMAT matches records to within step/1000 (SPADFileReader::GetVec3At).
      if (std::abs(az - g.az_deg(i)) > g.az_step_deg / 1e3 || std::abs(el - g.el_deg(j)) > g.el_step_deg / 1e3)
        fail(line_no(), "row at az " + std::string(tok[0]) + " el " + std::string(tok[1]) + "; expected az " +
                            text::shortest(g.az_deg(i)) + " el " + text::shortest(g.el_deg(j)) +
                            " (rows azimuth-major, elevation fastest, both ascending, no gaps)");
      r_.area.emplace_back(field(2) * area_scale_[0], field(3) * area_scale_[1], field(4) * area_scale_[2]);
      if (torque_cols_) {
        const auto& c = *torque_cols_;
        r_.torque.emplace_back(field(c[0]) * torque_scale_[0], field(c[1]) * torque_scale_[1],
                               field(c[2]) * torque_scale_[2]);
      }
    }
    if (r_.area.size() != expected)
      fail(last, "file ends after " + std::to_string(r_.area.size()) + " of " + std::to_string(expected) +
                     " records (truncated?)");
  }

  std::filesystem::path path_;
  bool unterminated_ = false;  // declared before lines_: the lines_ initializer sets it
  std::vector<std::string> lines_;
  size_t k_ = 0;
  SpadRecords r_;
  size_t columns_ = 0;  // fields per data row: one per unit on the units line
  std::optional<std::array<int, 3>> torque_cols_;
  double area_scale_[3] = {1, 1, 1}, torque_scale_[3] = {1, 1, 1};
};

}  // namespace

SpadRecords parse_spad(const std::filesystem::path& path) { return Parser(path, text::read_file(path)).run(); }

SpadRecords parse_spad_text(std::string_view bytes, const std::filesystem::path& name) {
  return Parser(name, bytes).run();
}

}  // namespace facetray
