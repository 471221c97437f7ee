#pragma once
// Neutral-atmosphere density models for drag: Vallado's exponential bands, a built-in 10-1000 km table, or a
// user CSV (docs/environment.md, "Atmosphere"). Altitudes are geometric heights above the spherical Earth, in m.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace facetray::env {

class Atmosphere {
 public:
  virtual ~Atmosphere() = default;
  // Mass density in kg/m^3 at altitude h (m). Throws InputError outside range_m(): never an invented value.
  virtual double density(double altitude_m) const = 0;
  // The altitudes (m) where density() is defined; second may be +infinity.
  virtual std::pair<double, double> range_m() const = 0;
  virtual std::string name() const = 0;
};

// rho = rho0 exp(-(h - h0)/H) with the 28 bands of Vallado, Fundamentals of Astrodynamics and Applications,
// Table 7-4 (after Wertz 1978).
// A band applies from its h0 up to the next band's h0; the last (1000 km) band is open-ended. Defined for h >= 0.
class ExponentialAtmosphere final : public Atmosphere {
 public:
  struct Band {
    double h0_km, rho0, scale_height_km;  // base altitude, base density (kg/m^3), scale height
  };
  static const std::vector<Band>& bands();
  double density(double altitude_m) const override;
  std::pair<double, double> range_m() const override;
  std::string name() const override { return "exponential (Vallado Table 7-4)"; }
};

// Log-linear interpolation of (altitude, density) nodes: ln(rho) is linear in h between nodes. Outside the first
// and last node density() throws InputError (no extrapolation).
class TabulatedAtmosphere final : public Atmosphere {
 public:
  // Nodes: strictly increasing altitudes (m) and positive densities (kg/m^3); at least two. `source` names them.
  TabulatedAtmosphere(std::vector<double> altitude_m, std::vector<double> density, std::string source);

  // The built-in data set: 10-1000 km every 10 km (US Standard Atmosphere 1976 low, CIRA-72 high), stored in
  // g/cm^3 as published and converted x1000 to kg/m^3.
  static TabulatedAtmosphere builtin();
  // A CSV of altitude [km], density [kg/m^3]; InputError with file:line for bad rows, altitudes that do not
  // strictly increase and densities that are not positive.
  static TabulatedAtmosphere from_csv(const std::filesystem::path& path);
  // The same from the file's bytes; `name` labels the messages.
  static TabulatedAtmosphere from_csv_text(std::string_view bytes, const std::filesystem::path& name);

  double density(double altitude_m) const override;
  std::pair<double, double> range_m() const override;
  std::string name() const override { return source_; }
  const std::vector<double>& altitudes_m() const { return h_; }
  const std::vector<double>& densities() const { return rho_; }

 private:
  std::vector<double> h_, rho_, log_rho_;
  std::string source_;
};

// "exponential" | "table" | "file:PATH" (a CSV as in TabulatedAtmosphere::from_csv). `where` prefixes messages.
std::unique_ptr<Atmosphere> make_atmosphere(const std::string& spec, const std::string& where);

}  // namespace facetray::env
