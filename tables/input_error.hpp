#pragma once
// The one exception type for bad user input (files, keys, values). Lives in the runtime so every layer shares it.
#include <stdexcept>
#include <string>

namespace facetray {

// Thrown for any bad user input (model file, mesh, table file, direction list, CLI value). The CLI exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line: message" (line omitted when 0): how every input error in every layer reads.
std::string located(const std::string& file, int line, const std::string& message);

}  // namespace facetray
