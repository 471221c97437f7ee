#pragma once
// Reads small numeric CSV files (atmosphere tables, attitude histories) row by row, keeping each row's line number
// so every error can say "file:line: ...".
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facetray::env {

struct CsvRow {
  int line = 0;                // 1-based line in the file
  std::vector<double> values;  // exactly the requested number of finite numbers
};

// Every data row of a comma-separated file with exactly `columns` finite numbers per row. Blank lines and lines
// starting with '#' are skipped; the first other line may be a header (any field that is not a number). `what`
// names the columns for messages, e.g. "altitude_km, density_kg_m3". Throws InputError (file:line) on a missing
// file, a row with the wrong field count, a field that is not a finite number, or a file with no data rows.
std::vector<CsvRow> read_numeric_csv(const std::filesystem::path& path, size_t columns, const std::string& what);
// The same from the file's bytes; `name` labels the messages.
std::vector<CsvRow> read_numeric_csv_text(std::string_view bytes, size_t columns, const std::string& what,
                                          const std::filesystem::path& name);

}  // namespace facetray::env
