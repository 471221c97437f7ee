// Numeric CSV rows with line numbers for the environment's data files (environment/csv_rows.hpp).
#include "environment/csv_rows.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tables/input_error.hpp"

namespace facetray::env {

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    out.push_back(trim(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Parses the whole field as one number; false if anything is left over or it does not parse.
bool parse_number(const std::string& field, double& out) {
  if (field.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && errno != ERANGE;
}

}  // namespace

namespace {

std::vector<CsvRow> parse_rows(std::istream& in, const std::string& file, size_t columns, const std::string& what) {
  std::vector<CsvRow> rows;
  std::string text;
  int line = 0;
  bool seen_first = false;  // only the first non-comment line may be a header
  while (std::getline(in, text)) {
    ++line;
    const std::string t = trim(text);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = split_commas(t);
    std::vector<double> values(fields.size());
    bool numeric = true;
    for (size_t k = 0; k < fields.size(); ++k) numeric = numeric && parse_number(fields[k], values[k]);
    if (!numeric && !seen_first) {  // header line
      seen_first = true;
      continue;
    }
    seen_first = true;
    if (fields.size() != columns)
      throw InputError(located(file, line,
                               "expected " + std::to_string(columns) + " comma-separated numbers (" + what + "), got " +
                                   std::to_string(fields.size()) + " fields"));
    for (size_t k = 0; k < fields.size(); ++k) {
      if (!parse_number(fields[k], values[k]))
        throw InputError(
            located(file, line,
                    "field " + std::to_string(k + 1) + " '" + fields[k] + "' is not a number (columns " + what + ")"));
      if (!std::isfinite(values[k]))
        throw InputError(
            located(file, line,
                    "field " + std::to_string(k + 1) + " '" + fields[k] + "' is not finite (columns " + what + ")"));
    }
    rows.push_back({line, std::move(values)});
  }
  if (rows.empty()) throw InputError(located(file, 0, "no data rows (expected columns " + what + ")"));
  return rows;
}

}  // namespace

std::vector<CsvRow> read_numeric_csv(const std::filesystem::path& path, size_t columns, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(located(path.string(), 0, "cannot open file (expected CSV with columns " + what + ")"));
  return parse_rows(in, path.string(), columns, what);
}

std::vector<CsvRow> read_numeric_csv_text(std::string_view bytes, size_t columns, const std::string& what,
                                          const std::filesystem::path& name) {
  std::istringstream in{std::string(bytes)};
  return parse_rows(in, name.string(), columns, what);
}

}  // namespace facetray::env
