// Located input-error messages (tables/input_error.hpp).
#include "tables/input_error.hpp"

namespace facetray {

std::string located(const std::string& file, int line, const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}

}  // namespace facetray
