// Direction lists for the CLI: "x,y,z" text to unit vectors, with file:line errors (cli/directions.hpp).
#include "cli/directions.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "tables/input_error.hpp"

namespace facetray::cli {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

}  // namespace

Eigen::Vector3d parse_vector(const std::string& text, const std::string& where) {
  const std::string expected = where + ": expected 'x,y,z', got '" + text + "'";
  Eigen::Vector3d v;
  size_t start = 0;
  for (int a = 0; a < 3; ++a) {
    const size_t comma = text.find(',', start);
    if ((a < 2) != (comma != std::string::npos)) throw InputError(expected);
    const std::string field = trim(text.substr(start, a < 2 ? comma - start : std::string::npos));
    const char* end = field.data() + field.size();
    const char* first = field.data() + (field.size() > 1 && field[0] == '+' ? 1 : 0);  // from_chars rejects '+'
    const auto r = std::from_chars(first, end, v[a]);
    if (field.empty() || r.ec != std::errc() || r.ptr != end) throw InputError(expected);
    start = comma + 1;
  }
  if (!v.allFinite()) throw InputError(where + ": components must be finite, got '" + text + "'");
  return v;
}

Eigen::Vector3d parse_direction(const std::string& text, const std::string& where) {
  const Eigen::Vector3d v = parse_vector(text, where);
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0)) throw InputError(where + ": direction must be nonzero, got '" + text + "'");
  return (v / m).normalized();  // scaled first so 1e300-sized components do not overflow the norm
}

std::vector<Eigen::Vector3d> parse_directions(const std::vector<std::string>& dir_args, const std::string& dirs_file) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& arg : dir_args) out.push_back(parse_direction(arg, "--dir"));
  if (dirs_file.empty()) return out;
  std::ifstream in(dirs_file, std::ios::binary);
  if (!in) throw InputError(dirs_file + ": cannot open direction file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw InputError(dirs_file + ": read error");
  for (const auto& d : parse_direction_text(bytes.str(), dirs_file)) out.push_back(d);
  return out;
}

std::vector<Eigen::Vector3d> parse_direction_text(std::string_view bytes, const std::string& name) {
  std::vector<Eigen::Vector3d> out;
  std::istringstream in{std::string(bytes)};
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string body = trim(line.substr(0, line.find('#')));
    if (body.empty()) continue;
    out.push_back(parse_direction(body, name + ":" + std::to_string(n)));
  }
  return out;
}

}  // namespace facetray::cli
