#pragma once
// An independent checker for SPAD files against GMAT's reader rules (docs/spad-and-csv.md), stricter than
// parse_spad: it reports every violation instead of stopping at the first.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facetray {

// Every violation as "file:line: message" (line omitted for whole-file problems), in file order; empty = passes.
// Never throws for file content; an unreadable file is one violation.
std::vector<std::string> check_spad(const std::filesystem::path& path);
// The same from the file's bytes; `name` only labels the messages.
std::vector<std::string> check_spad_text(std::string_view bytes, const std::filesystem::path& name);

}  // namespace facetray
