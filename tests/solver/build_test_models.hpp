#pragma once
// Small models for the table-builder tests (tests/solver and tests/cli): written to a fresh temp folder.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tables/table_data.hpp"

namespace facetray::build_test {

namespace fs = std::filesystem;

// A fresh empty folder under the system temp folder, removed by the destructor.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() / ("facetray-build-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& f) const { return path / f; }
};

// The az x el grid with these steps (degrees).
inline Grid grid_of(double az, double el) {
  Grid g;
  g.az_step_deg = az;
  g.el_step_deg = el;
  return g;
}

inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Axis-aligned box centred at the origin with half sizes (hx, hy, hz), wound outward.
inline std::string box_obj(double hx, double hy, double hz) {
  std::ostringstream s;
  s.precision(17);
  for (int k = 0; k < 8; ++k) {
    // v1 (-,-,-) v2 (+,-,-) v3 (+,+,-) v4 (-,+,-), then the same at +z.
    const int sx = (k % 4 == 1 || k % 4 == 2) ? 1 : -1, sy = (k % 4 >= 2) ? 1 : -1, sz = k >= 4 ? 1 : -1;
    s << "v " << sx * hx << " " << sy * hy << " " << sz * hz << "\n";
  }
  s << "f 1 4 3\nf 1 3 2\n"    // -z
       "f 5 6 7\nf 5 7 8\n"    // +z
       "f 1 2 6\nf 1 6 5\n"    // -y
       "f 4 8 7\nf 4 7 3\n"    // +y
       "f 1 5 8\nf 1 8 4\n"    // -x
       "f 2 3 7\nf 2 7 6\n";   // +x
  return s.str();
}

// Square of side a in the z = 0 plane centred at the origin, normal +z (an open, two-sided panel).
inline std::string square_obj(double a) {
  std::ostringstream s;
  s.precision(17);
  const double h = a / 2;
  s << "v " << -h << " " << -h << " 0\nv " << h << " " << -h << " 0\nv " << h << " " << h << " 0\nv " << -h << " "
    << h << " 0\nf 1 2 3\nf 1 3 4\n";
  return s.str();
}

struct Optics {
  double specular, diffuse, drag_cd;
  double emissivity = -1.0;  // >= 0: thermal = "equilibrium" with this emissivity; < 0: no re-emission
};

// The box (half sizes 0.5, 1, 1.5 m) in one material, torques about an off-centre reference point.
inline fs::path write_box_model(const fs::path& dir, Optics m = {0.3, 0.2, 2.2}, const std::string& extra = "") {
  write_text(dir / "box.obj", box_obj(0.5, 1.0, 1.5));
  std::ostringstream s;
  s.precision(17);
  s << "name = \"box\"\nreference_point = [0.1, -0.2, 0.3]\n\n[materials.foil]\nspecular = " << m.specular
    << "\ndiffuse = " << m.diffuse << "\ndrag_cd = " << m.drag_cd << "\n\n[[components]]\nname = \"bus\"\n"
    << "mesh = \"box.obj\"\nmaterial = \"foil\"\n" << extra;
  write_text(dir / "box.toml", s.str());
  return dir / "box.toml";
}

// Two parallel square panels 0.4 m apart, the smaller one offset so it shadows part of the larger one for
// many directions; each panel has its own front and back materials.
inline fs::path write_plates_model(const fs::path& dir, Optics cells = {0.1, 0.2, 2.0},
                                   Optics kapton = {0.4, 0.3, 2.4}, Optics mli = {0.05, 0.6, 2.2}) {
  write_text(dir / "big.obj", square_obj(1.0));
  write_text(dir / "small.obj", square_obj(0.6));
  std::ostringstream s;
  s.precision(17);
  auto material = [&s](const char* name, Optics m) {
    s << "[materials." << name << "]\nspecular = " << m.specular << "\ndiffuse = " << m.diffuse
      << "\ndrag_cd = " << m.drag_cd << "\n";
    if (m.emissivity >= 0.0) s << "emissivity = " << m.emissivity << "\nthermal = \"equilibrium\"\n";
    s << "\n";
  };
  s << "name = \"plates\"\nreference_point = [0.05, 0.0, 0.1]\n\n";
  material("cells", cells);
  material("kapton", kapton);
  material("mli", mli);
  s << "[[components]]\nname = \"big\"\nmesh = \"big.obj\"\nmaterial = \"cells\"\nback_material = \"kapton\"\n\n"
       "[[components]]\nname = \"small\"\nmesh = \"small.obj\"\nmaterial = \"mli\"\nback_material = \"kapton\"\n"
       "translate = [0.15, 0.1, 0.4]\n";
  write_text(dir / "plates.toml", s.str());
  return dir / "plates.toml";
}

}  // namespace facetray::build_test
