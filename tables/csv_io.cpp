// CSV table reader and writer (docs/spad-and-csv.md).
#include "tables/csv_io.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <set>

#include "facetray/version.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray {
namespace {

constexpr const char* kFormat = "facetray-csv";
constexpr int kCsvVersion = 1;
const char* const kDirColumns[] = {"az_deg", "el_deg", "dir_x", "dir_y", "dir_z"};

// Header values stay on one line: backslash, CR, LF and other control bytes escaped; ':' too in keys.
std::string escape(const std::string& s, bool colon) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if ((c < 0x20 && c != '\t') || c == 0x7f || (colon && c == ':'))
      out += text::format("\\x%02x", c);
    else
      out += static_cast<char>(c);
  }
  return out;
}

std::optional<std::string> unescape(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\') {
      out += s[i];
      continue;
    }
    if (++i >= s.size()) return std::nullopt;
    if (s[i] == '\\')
      out += '\\';
    else if (s[i] == 'n')
      out += '\n';
    else if (s[i] == 'r')
      out += '\r';
    else if (s[i] == 'x' && i + 2 < s.size()) {
      unsigned v = 0;
      const auto r = std::from_chars(s.data() + i + 1, s.data() + i + 3, v, 16);
      if (r.ec != std::errc() || r.ptr != s.data() + i + 3) return std::nullopt;
      out += static_cast<char>(v);
      i += 2;
    } else {
      return std::nullopt;
    }
  }
  return out;
}

// A channel value: any float text, including the nan / inf that to_chars prints.
std::optional<float> parse_value(std::string_view tok) {
  tok = text::trim(tok);
  if (tok == "nan" || tok == "-nan") return std::numeric_limits<float>::quiet_NaN();
  if (tok == "inf") return std::numeric_limits<float>::infinity();
  if (tok == "-inf") return -std::numeric_limits<float>::infinity();
  float v = 0.0f;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || tok.empty()) return std::nullopt;
  return v;
}

[[noreturn]] void fail_at(const std::filesystem::path& path, size_t k, const std::string& msg) {
  throw InputError(located(path, static_cast<int>(k) + 1, msg));
}

void check_table(const TableData& t, const std::string& where) {
  const Grid& g = t.grid;
  if (!g.valid() || g.az_step_deg < kMinGridStepDeg || g.el_step_deg < kMinGridStepDeg)
    throw InputError(where + ": invalid grid steps " + text::shortest(g.az_step_deg) + " / " +
                     text::shortest(g.el_step_deg) + " deg");
  if (t.values.size() != t.channels.size() * g.size())
    throw InputError(where + ": " + std::to_string(t.values.size()) + " values for " +
                     std::to_string(t.channels.size()) + " channels of " + std::to_string(g.size()) + " directions");
  for (const auto& c : t.channels)
    if (c.empty() || c.find_first_of(", \t\r\n\"") != std::string::npos)
      throw InputError(where + ": channel name '" + c + "' cannot be a CSV column title");
}

// The whole CSV text: '#' header lines, the column titles, one row per direction.
void format_csv(std::ostream& o, const TableData& t) {
  const Grid& g = t.grid;
  const Eigen::Vector3d& r = t.reference_point;
  o << "# facetray attitude table, CSV form (docs/spad-and-csv.md)\n"
    << "# format: " << kFormat << "\n# format_version: " << kCsvVersion << "\n"
    << "# written_by: facetray " << FACETRAY_VERSION << "\n"
    << "# grid.az_step_deg: " << text::shortest(g.az_step_deg) << "\n"
    << "# grid.el_step_deg: " << text::shortest(g.el_step_deg) << "\n"
    << "# grid.n_az: " << g.n_az() << "\n# grid.n_el: " << g.n_el() << "\n"
    << "# rows: " << g.size() << ", elevation-major (el ascending from -90), azimuth fastest (ascending from -180)\n"
    << "# reference_point: " << text::shortest(r.x()) << " " << text::shortest(r.y()) << " " << text::shortest(r.z())
    << "\n"
    << "# units: az_deg el_deg degrees; dir_* unit vector; *.force.* and lit_area m^2 (force per unit pressure); "
       "*.torque.* m^3 (torque per unit pressure about reference_point, metres, body frame)\n"
    << "# conventions: dir = body-frame unit vector from the spacecraft to the Sun (srp.*) or along the velocity "
       "relative to the air (drag.*); az = atan2(y, x), el = asin(z); srp.* per unit P, drag.* per unit q = rho v^2 "
       "/ 2; forces in their physical direction\n";
  for (const auto& [k, v] : t.metadata) o << "# meta." << escape(k, true) << ": " << escape(v, false) << "\n";
  for (const char* c : kDirColumns) o << c << (c == kDirColumns[4] ? "" : ",");
  for (const auto& c : t.channels) o << "," << c;
  o << "\n";
  for (int j = 0; j < g.n_el(); ++j)
    for (int i = 0; i < g.n_az(); ++i) {
      const Eigen::Vector3d d = g.direction(i, j);
      o << text::shortest(g.az_deg(i)) << "," << text::shortest(g.el_deg(j)) << "," << text::shortest(d.x()) << ","
        << text::shortest(d.y()) << "," << text::shortest(d.z());
      const size_t idx = g.index(i, j);
      for (size_t c = 0; c < t.channels.size(); ++c) o << "," << text::shortest(t.values[c * g.size() + idx]);
      o << "\n";
    }
}

}  // namespace

void write_csv(const TableData& t, const std::filesystem::path& path) {
  check_table(t, path.string());
  text::write_atomically(path, [&](std::ostream& o) { format_csv(o, t); });
}

TableData read_csv(const std::filesystem::path& path) { return read_csv_text(text::read_file(path), path); }

TableData read_csv_text(std::string_view bytes, const std::filesystem::path& path) {
  const auto lines = text::split_lines(bytes);
  auto fail = [&](size_t line_index, const std::string& msg) { fail_at(path, line_index, msg); };
  if (lines.empty()) throw InputError(located(path, 0, "empty file: not a facetray CSV table"));
  TableData t;
  std::map<std::string, std::pair<std::string, size_t>> keys;  // header key -> (value, line index)
  size_t k = 0;
  for (; k < lines.size(); ++k) {
    if (text::trim(lines[k]).empty()) continue;
    if (lines[k].front() != '#') break;
    // "# key: value", the value verbatim (escaped by the writer), so leading / trailing blanks survive.
    std::string_view body(lines[k]);
    body.remove_prefix(body.size() > 1 && body[1] == ' ' ? 2 : 1);
    const size_t colon = body.find(": ");
    if (colon == std::string_view::npos) continue;  // free-text comment
    const auto key = unescape(text::trim(body.substr(0, colon)));
    const auto value = unescape(body.substr(colon + 2));
    if (!key || !value) fail(k, "bad escape sequence in header line");
    keys[*key] = {*value, k};
  }
  auto get = [&](const std::string& key) -> const std::pair<std::string, size_t>& {
    const auto it = keys.find(key);
    if (it == keys.end()) fail_at(path, std::min(k, lines.size() - 1), "header has no '# " + key + ":' line");
    return it->second;
  };
  auto number = [&](const std::string& key) {
    const auto& [v, line] = get(key);
    const auto x = text::parse_double(v);
    if (!x) fail_at(path, line, "key '" + key + "': '" + v + "' is not a number");
    return *x;
  };
  if (const auto& f = get("format"); f.first != kFormat)
    fail(f.second, "format '" + f.first + "'; expected " + kFormat);
  if (const auto& v = get("format_version"); v.first != std::to_string(kCsvVersion))
    fail(v.second, "format_version '" + v.first + "'; this facetray reads version " + std::to_string(kCsvVersion));
  t.grid.az_step_deg = number("grid.az_step_deg");
  t.grid.el_step_deg = number("grid.el_step_deg");
  const Grid& g = t.grid;
  if (!g.valid() || g.az_step_deg < kMinGridStepDeg || g.el_step_deg < kMinGridStepDeg)
    fail(get("grid.az_step_deg").second,
         "grid steps must divide 360 / 180 deg and be >= " + text::shortest(kMinGridStepDeg));
  {
    const auto& [v, line] = get("reference_point");
    const auto tok = text::split_ws(v);
    bool ok = tok.size() == 3;
    for (int a = 0; ok && a < 3; ++a) {
      const auto x = text::parse_double(tok[a]);
      ok = x.has_value();
      if (ok) t.reference_point[a] = *x;
    }
    if (!ok) fail(line, "key 'reference_point': expected three numbers 'x y z'");
  }
  for (const auto& [key, entry] : keys) {
    if (text::starts_with(key, "meta.")) t.metadata[key.substr(5)] = entry.first;
    if (key == "written_by" && text::starts_with(entry.first, "facetray ")) t.written_by = entry.first.substr(9);
  }

  if (k >= lines.size()) fail(lines.size() - 1, "no column title line after the header (truncated?)");
  const auto title = text::split(text::trim(lines[k]), ',');
  for (int c = 0; c < 5; ++c)
    if (static_cast<int>(title.size()) <= c || text::trim(title[c]) != kDirColumns[c])
      fail(k, std::string("column ") + std::to_string(c + 1) + " must be '" + kDirColumns[c] + "'");
  std::set<std::string> seen;
  for (size_t c = 5; c < title.size(); ++c) {
    const std::string name(text::trim(title[c]));
    if (name.empty() || !seen.insert(name).second) fail(k, "empty or duplicate channel column '" + name + "'");
    t.channels.push_back(name);
  }
  const size_t title_line = k++;
  // Count rows before allocating, so a lying header cannot make us allocate a huge table.
  std::vector<size_t> rows;
  for (size_t n = k; n < lines.size(); ++n)
    if (!text::trim(lines[n]).empty()) rows.push_back(n);
  if (rows.size() != g.size())
    fail(rows.empty() ? title_line : rows.back(),
         std::to_string(rows.size()) + " data rows; the grid needs " + std::to_string(g.size()) + " (truncated?)");
  t.values.assign(t.channels.size() * g.size(), 0.0f);
  const size_t fields = 5 + t.channels.size();
  for (size_t r = 0; r < rows.size(); ++r) {
    const size_t n = rows[r];
    const auto tok = text::split(text::trim(lines[n]), ',');
    if (tok.size() != fields)
      fail(n, std::to_string(tok.size()) + " fields; the title line has " + std::to_string(fields));
    const int i = static_cast<int>(r % g.n_az()), j = static_cast<int>(r / g.n_az());
    double lead[5];
    for (int c = 0; c < 5; ++c) {
      const auto x = text::parse_double(tok[c]);
      if (!x) fail(n, "field " + std::to_string(c + 1) + " '" + std::string(tok[c]) + "' is not a number");
      lead[c] = *x;
    }
    const Eigen::Vector3d d = g.direction(i, j);
    if (std::abs(lead[0] - g.az_deg(i)) > 1e-6 || std::abs(lead[1] - g.el_deg(j)) > 1e-6 ||
        (Eigen::Vector3d(lead[2], lead[3], lead[4]) - d).norm() > 1e-6)
      fail(n, "row at az " + std::string(tok[0]) + " el " + std::string(tok[1]) + "; expected az " +
                  text::shortest(g.az_deg(i)) + " el " + text::shortest(g.el_deg(j)) +
                  " and its direction (rows elevation-major, azimuth fastest)");
    for (size_t c = 0; c < t.channels.size(); ++c) {
      const auto v = parse_value(tok[5 + c]);
      if (!v) fail(n, "column '" + t.channels[c] + "': '" + std::string(tok[5 + c]) + "' is not a number");
      t.values[c * g.size() + g.index(i, j)] = *v;
    }
  }
  return t;
}

}  // namespace facetray
