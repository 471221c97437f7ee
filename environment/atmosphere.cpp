// Atmosphere density models: exponential bands, log-linear tables, CSV input (environment/atmosphere.hpp).
#include "environment/atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "environment/csv_rows.hpp"
#include "environment/harris_priester.hpp"
#include "environment/msis_atmosphere.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::env {

namespace {

std::string km(double h_m) {
  std::ostringstream s;
  s.precision(6);
  s << h_m / 1000.0 << " km";
  return s.str();
}

// Built-in table, g/cm^3 at 10, 20, ..., 1000 km (US Standard Atmosphere 1976 / CIRA-72 compilation).
constexpr double kTableGramsPerCm3[100] = {
    4.02e-04, 8.34e-05, 1.57e-05, 3.18e-06, 8.37e-07, 2.33e-07, 5.86e-08, 1.40e-08, 2.99e-09, 5.17e-10,
    8.42e-11, 1.84e-11, 7.36e-12, 3.78e-12, 2.19e-12, 1.37e-12, 9.00e-13, 6.15e-13, 4.32e-13, 3.10e-13,
    2.27e-13, 1.68e-13, 1.26e-13, 9.58e-14, 7.35e-14, 5.68e-14, 4.43e-14, 3.48e-14, 2.75e-14, 2.18e-14,
    1.74e-14, 1.40e-14, 1.13e-14, 9.10e-15, 7.39e-15, 6.02e-15, 4.92e-15, 4.03e-15, 3.31e-15, 2.72e-15,
    2.25e-15, 1.86e-15, 1.54e-15, 1.28e-15, 1.07e-15, 8.89e-16, 7.43e-16, 6.22e-16, 5.22e-16, 4.39e-16,
    3.71e-16, 3.13e-16, 2.66e-16, 2.26e-16, 1.93e-16, 1.65e-16, 1.41e-16, 1.22e-16, 1.05e-16, 9.14e-17,
    7.96e-17, 6.97e-17, 6.12e-17, 5.41e-17, 4.79e-17, 4.27e-17, 3.82e-17, 3.44e-17, 3.10e-17, 2.82e-17,
    2.57e-17, 2.35e-17, 2.16e-17, 1.99e-17, 1.84e-17, 1.71e-17, 1.59e-17, 1.49e-17, 1.39e-17, 1.31e-17,
    1.23e-17, 1.16e-17, 1.10e-17, 1.04e-17, 9.86e-18, 9.37e-18, 8.91e-18, 8.48e-18, 8.09e-18, 7.72e-18,
    7.37e-18, 7.04e-18, 6.74e-18, 6.45e-18, 6.18e-18, 5.92e-18, 5.68e-18, 5.44e-18, 5.22e-18, 5.02e-18};

}  // namespace

const std::vector<ExponentialAtmosphere::Band>& ExponentialAtmosphere::bands() {
  // Vallado, Fundamentals of Astrodynamics and Applications, Table 7-4 (after Wertz 1978): h0 km, rho0, H km.
  static const std::vector<Band> table = {
      {0, 1.225, 7.249},        {25, 3.899e-2, 6.349},    {30, 1.774e-2, 6.682},    {40, 3.972e-3, 7.554},
      {50, 1.057e-3, 8.382},    {60, 3.206e-4, 7.714},    {70, 8.770e-5, 6.549},    {80, 1.905e-5, 5.799},
      {90, 3.396e-6, 5.382},    {100, 5.297e-7, 5.877},   {110, 9.661e-8, 7.263},   {120, 2.438e-8, 9.473},
      {130, 8.484e-9, 12.636},  {140, 3.845e-9, 16.149},  {150, 2.070e-9, 22.523},  {180, 5.464e-10, 29.740},
      {200, 2.789e-10, 37.105}, {250, 7.248e-11, 45.546}, {300, 2.418e-11, 53.628}, {350, 9.158e-12, 53.298},
      {400, 3.725e-12, 58.515}, {450, 1.585e-12, 60.828}, {500, 6.967e-13, 63.822}, {600, 1.454e-13, 71.835},
      {700, 3.614e-14, 88.667}, {800, 1.170e-14, 124.64}, {900, 5.245e-15, 181.05}, {1000, 3.019e-15, 268.00}};
  return table;
}

double ExponentialAtmosphere::density(double altitude_m) const {
  if (!(altitude_m >= 0.0))  // also rejects NaN
    throw InputError("exponential atmosphere: altitude " + km(altitude_m) +
                     " is below the surface (the model starts at 0 km)");
  const double h = altitude_m / 1000.0;
  const auto& b = bands();
  // The band with the largest h0 <= h: upper_bound finds the first band above h.
  auto it = std::upper_bound(b.begin(), b.end(), h, [](double x, const Band& band) { return x < band.h0_km; });
  const Band& band = *(it - 1);
  // rho = rho0 exp(-(h - h0)/H): the exponential model of Vallado, Table 7-4 (after Wertz 1978).
  return band.rho0 * std::exp(-(h - band.h0_km) / band.scale_height_km);
}

std::pair<double, double> ExponentialAtmosphere::range_m() const {
  return {0.0, std::numeric_limits<double>::infinity()};
}

TabulatedAtmosphere::TabulatedAtmosphere(std::vector<double> altitude_m, std::vector<double> density,
                                         std::string source)
    : h_(std::move(altitude_m)), rho_(std::move(density)), source_(std::move(source)) {
  if (h_.size() != rho_.size() || h_.size() < 2)
    throw InputError(source_ + ": an atmosphere table needs at least two (altitude, density) rows");
  for (size_t k = 0; k < h_.size(); ++k) {
    if (!std::isfinite(h_[k]) || !std::isfinite(rho_[k]))
      throw InputError(source_ + ": row " + std::to_string(k + 1) + " is not finite");
    if (!(rho_[k] > 0.0)) throw InputError(source_ + ": row " + std::to_string(k + 1) + ": density must be > 0");
    if (k > 0 && !(h_[k] > h_[k - 1]))
      throw InputError(source_ + ": row " + std::to_string(k + 1) + ": altitudes must strictly increase");
  }
  log_rho_.resize(rho_.size());
  std::transform(rho_.begin(), rho_.end(), log_rho_.begin(), [](double r) { return std::log(r); });
}

TabulatedAtmosphere TabulatedAtmosphere::builtin() {
  std::vector<double> h(100), rho(100);
  for (int k = 0; k < 100; ++k) {
    h[k] = 10000.0 * (k + 1);
    rho[k] = kTableGramsPerCm3[k] * 1000.0;  // 1 g/cm^3 = 1000 kg/m^3
  }
  return TabulatedAtmosphere(std::move(h), std::move(rho), "built-in density table (USSA-76 / CIRA-72)");
}

namespace {

TabulatedAtmosphere from_rows(const std::vector<CsvRow>& rows, const std::string& file);

}  // namespace

TabulatedAtmosphere TabulatedAtmosphere::from_csv(const std::filesystem::path& path) {
  return from_rows(read_numeric_csv(path, 2, "altitude_km, density_kg_m3"), path.string());
}

TabulatedAtmosphere TabulatedAtmosphere::from_csv_text(std::string_view bytes, const std::filesystem::path& name) {
  return from_rows(read_numeric_csv_text(bytes, 2, "altitude_km, density_kg_m3", name), name.string());
}

namespace {

TabulatedAtmosphere from_rows(const std::vector<CsvRow>& rows, const std::string& file) {
  std::vector<double> h, rho;
  for (const auto& row : rows) {
    const double alt_km = row.values[0], d = row.values[1];
    if (!(d > 0.0))
      throw InputError(located(file, row.line, "density " + std::to_string(d) + " kg/m^3 must be positive"));
    if (!h.empty() && !(alt_km * 1000.0 > h.back()))
      throw InputError(
          located(file, row.line,
                  "altitude " + std::to_string(alt_km) + " km does not increase (altitudes must strictly increase)"));
    h.push_back(alt_km * 1000.0);
    rho.push_back(d);
  }
  if (h.size() < 2) throw InputError(located(file, 0, "an atmosphere table needs at least two data rows"));
  return TabulatedAtmosphere(std::move(h), std::move(rho), file);
}

}  // namespace

double TabulatedAtmosphere::density(double altitude_m) const {
  if (!(altitude_m >= h_.front() && altitude_m <= h_.back()))
    throw InputError(source_ + ": altitude " + km(altitude_m) + " is outside the table's range " + km(h_.front()) +
                     " .. " + km(h_.back()) + " (no extrapolation; use the exponential model there)");
  auto it = std::upper_bound(h_.begin(), h_.end(), altitude_m);
  const size_t k = std::min(static_cast<size_t>(it - h_.begin()), h_.size() - 1) - 1;
  const double f = (altitude_m - h_[k]) / (h_[k + 1] - h_[k]);
  // Log-linear: ln rho(h) = ln rho_k + f (ln rho_k+1 - ln rho_k), i.e. exponential between nodes.
  return std::exp(log_rho_[k] + f * (log_rho_[k + 1] - log_rho_[k]));
}

std::pair<double, double> TabulatedAtmosphere::range_m() const { return {h_.front(), h_.back()}; }

namespace {

// "k=v,k=v" after a model name; every key must be one of `allowed`.
std::map<std::string, std::string> parse_parameters(const std::string& text, const std::string& model,
                                                    const std::vector<std::string>& allowed,
                                                    const std::string& where) {
  std::map<std::string, std::string> out;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(where + ": " + model + ": '" + item + "' is not KEY=VALUE (keys: " + list + ")");
    const std::string key = item.substr(0, eq);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(where + ": " + model + ": unknown key '" + key + "' (keys: " + list + ")");
    if (!out.emplace(key, item.substr(eq + 1)).second)
      throw InputError(where + ": " + model + ": key '" + key + "' is given twice");
    start = end + 1;
  }
  return out;
}

double number(const std::map<std::string, std::string>& p, const std::string& key, double fallback,
              const std::string& model, const std::string& where) {
  auto it = p.find(key);
  if (it == p.end()) return fallback;
  const auto v = text::parse_double(it->second);
  if (!v) throw InputError(where + ": " + model + ": " + key + " = '" + it->second + "' is not a number");
  return *v;
}

}  // namespace

std::unique_ptr<Atmosphere> make_atmosphere(const std::string& spec, const std::string& where) {
  if (spec == "exponential") return std::make_unique<ExponentialAtmosphere>();
  if (spec == "table") return std::make_unique<TabulatedAtmosphere>(TabulatedAtmosphere::builtin());
  if (spec.rfind("file:", 0) == 0 && spec.size() > 5)
    return std::make_unique<TabulatedAtmosphere>(TabulatedAtmosphere::from_csv(spec.substr(5)));
  const size_t colon = spec.find(':');
  const std::string model = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (model == "harris-priester") {
    const auto p = rest.empty() ? std::map<std::string, std::string>{} : parse_parameters(rest, model, {"n"}, where);
    try {
      return std::make_unique<HarrisPriesterAtmosphere>(number(p, "n", 4.0, model, where));
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  if (model == "nrlmsise00") {
    const auto p = rest.empty() ? std::map<std::string, std::string>{}
                                : parse_parameters(rest, model, {"f107", "f107a", "ap", "space_weather"}, where);
    if (auto sw = p.find("space_weather"); sw != p.end()) {
      if (p.size() > 1)
        throw InputError(where + ": nrlmsise00: space_weather= gives F10.7 and Ap itself; drop f107, f107a and ap");
      return std::make_unique<NrlmsiseAtmosphere>(SpaceWeather::from_csv(sw->second));
    }
    try {
      // Defaults: the moderate-activity reference point of the model's check cases (F10.7 = F10.7A = 150, Ap = 4).
      return std::make_unique<NrlmsiseAtmosphere>(number(p, "f107", 150.0, model, where),
                                                  number(p, "f107a", 150.0, model, where),
                                                  number(p, "ap", 4.0, model, where));
    } catch (const InputError& e) {
      const std::string m = e.what();
      throw InputError(m.rfind(where, 0) == 0 ? m : where + ": " + m);
    }
  }
  throw InputError(where + ": unknown atmosphere '" + spec +
                   "' (expected exponential, table, file:PATH, harris-priester[:n=N], "
                   "nrlmsise00[:f107=F,f107a=F,ap=A] or nrlmsise00:space_weather=PATH)");
}

}  // namespace facetray::env
