#pragma once
// Typed, validated access to one TOML table for facetray's TOML readers (model files, the RCD control file): every
// failure is an InputError that names the file, the line and the key (docs/model-format.md, "Errors").
#include <Eigen/Core>
#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace facetray::detail {

// "a string", "an integer", ... for messages such as "expected a number, got a string".
std::string toml_type_name(const toml::node& node);

// Shortest round-trippable-looking text for a number in a message ("0.1", "1e-05").
std::string format_number(double value);

class TomlTable {
 public:
  // `where` names the table in messages: "[materials.mli]", "[[components]] 'bus'"; "" for the top level.
  TomlTable(const toml::table& table, std::string file, std::string where);

  const toml::table& raw() const { return table_; }
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  int line() const;                                 // where the table starts (its header)
  int key_line(std::string_view key) const;         // the key's line, or the table's when absent
  const toml::node* node(std::string_view key) const;  // nullptr when absent

  // Unknown keys are errors; the message suggests the allowed key nearest by edit distance.
  void reject_unknown(const std::vector<std::string>& allowed) const;

  // Throws InputError "file:line: key 'k' in <where>: <what>" at the key's line.
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  // Same, at an explicit line (an array element, a value inside an inline table).
  [[noreturn]] void fail_at(int line, std::string_view key, const std::string& what) const;

  // Typed getters: std::nullopt when the key is absent; InputError on a wrong type or a non-finite number.
  std::optional<std::string> string(std::string_view key) const;
  std::optional<double> number(std::string_view key) const;                   // integer or float, finite
  std::optional<double> number_in(std::string_view key, double lo, double hi) const;  // closed interval
  std::optional<double> positive(std::string_view key) const;                 // > 0
  std::optional<int64_t> integer_in(std::string_view key, int64_t lo, int64_t hi) const;
  std::optional<Eigen::Vector3d> vec3(std::string_view key) const;            // exactly 3 finite numbers
  std::optional<Eigen::Matrix3d> mat3(std::string_view key) const;            // 9 numbers or [[3],[3],[3]]
  const toml::table* table(std::string_view key) const;                       // must be a table if present
  const toml::array* array(std::string_view key) const;                       // must be an array if present

  std::string required_string(std::string_view key) const;  // absent -> "missing required key"

 private:
  std::string label(std::string_view key) const;   // "key 'k' in <where>" or "key 'k'"
  double element_number(const toml::node& n, std::string_view key) const;

  const toml::table& table_;
  std::string file_;
  std::string where_;
};

}  // namespace facetray::detail
