#pragma once
// Small text helpers for the CSV and SPAD formats: strict number parsing, shortest round-trip
// printing and atomic file writes (temp file in the same folder, then rename).
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace facetray::text {

std::string_view trim(std::string_view s);
bool starts_with(std::string_view s, std::string_view prefix);
// Whitespace-separated tokens (space, tab, CR).
std::vector<std::string_view> split_ws(std::string_view s);
// Splits on every `sep` (empty fields kept).
std::vector<std::string_view> split(std::string_view s, char sep);

// The whole token (after trimming) as a finite number, else nullopt. Accepts a leading '+'; rejects "inf"/"nan".
std::optional<double> parse_double(std::string_view token);
// The whole token as a base-10 integer (optional sign), else nullopt.
std::optional<long long> parse_int(std::string_view token);

// Shortest text that reads back to the same value (std::to_chars): float round-trips bit-exactly.
std::string shortest(double v);
std::string shortest(float v);
// printf-style formatting into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// The lines of text, trailing '\r' removed; *unterminated (if given) is set when the last line has no '\n'.
std::vector<std::string> split_lines(std::string_view bytes, bool* unterminated = nullptr);

// The whole file; InputError naming the file when it cannot be read (or is a folder).
std::string read_file(const std::filesystem::path& path);

// Every line of a text file, trailing '\r' removed. InputError naming the file when it cannot be read.
// *unterminated (if given) is set when the last line has no end-of-line: the usual sign of a truncated file.
std::vector<std::string> read_lines(const std::filesystem::path& path, bool* unterminated = nullptr);

// Writes through `body` into a temp file beside `path`, then renames it over `path`; the temp file is removed on any
// failure, so `path` is either the old file or the complete new one. InputError when the folder is not writable.
// `verify`, when given, runs on the finished temp file before the rename; if it throws, nothing is renamed.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& body,
                      const std::function<void(const std::filesystem::path& temp)>& verify = {});

}  // namespace facetray::text
