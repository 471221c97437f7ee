#pragma once
// Reads a history CSV that a command wrote (orbit, simulate) into rows of named values: one helper for every test
// that checks such a file against its own closed forms.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace facetray::test {

inline std::vector<std::map<std::string, double>> read_csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, double> row;
    size_t k = 0;
    for (std::string f; std::getline(ls, f, ',') && k < names.size(); ++k) row[names[k]] = std::stod(f);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace facetray::test
