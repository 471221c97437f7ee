#pragma once
// Direction lists for the CLI (`solve`, `query`): "x,y,z" per --dir and per line of a --dirs file.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace facetray::cli {

// Parses one "x,y,z" (spaces allowed around numbers) as is: a point or offset. InputError naming `where` on
// malformed text or a non-finite component.
Eigen::Vector3d parse_vector(const std::string& text, const std::string& where);

// Parses one "x,y,z" (spaces allowed around numbers) into a unit vector. `where` names the source in messages
// ("--dir" or "FILE:line"). InputError on malformed text, a non-finite component, or a zero vector.
Eigen::Vector3d parse_direction(const std::string& text, const std::string& where);

// Every --dir argument in order, then every line of dirs_file ("" = none): blank lines and '#' comments (whole
// line or trailing) are skipped. Returns unit vectors. InputError naming "--dir" or "FILE:line" on bad input, or
// the file when it cannot be opened.
std::vector<Eigen::Vector3d> parse_directions(const std::vector<std::string>& dir_args, const std::string& dirs_file);
// The directions of a direction file's bytes (one X,Y,Z per line, '#' comments); `name` labels the messages.
std::vector<Eigen::Vector3d> parse_direction_text(std::string_view bytes, const std::string& name);

}  // namespace facetray::cli
