// Time-series plot of a simulate run (cli/simulate_plot.hpp).
#include "cli/simulate_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "cli/font.hpp"
#include "cli/png_image.hpp"

namespace facetray::cli {
namespace {

using dyn::kSourceCount;
using dyn::Source;
using dyn::source_name;

constexpr int kWidth = 1280, kPanelHeight = 230, kLeft = 110, kRight = 300, kTop = 40, kGap = 50, kScale = 2;
const Rgb kInk{30, 30, 30}, kGrid{225, 225, 225}, kWhite{255, 255, 255};
const Rgb kColours[] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {0, 0, 0},       {148, 103, 189},
                        {255, 127, 14}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
const Rgb kTotalColour{190, 190, 190};

struct Series {
  std::string label;
  std::vector<double> y;
};

// A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks over span.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string tick_text(double v, double step) {
  char buf[32];
  if (std::abs(v) < 1e-12 * step) v = 0.0;
  if (step >= 1.0 && std::abs(v) < 1e6)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void draw_panel(Image& img, int top, const std::string& title, const std::vector<double>& t,
                const std::vector<Series>& series, bool log_scale, bool last) {
  const int x0 = kLeft, x1 = kWidth - kRight, y0 = top, y1 = top + kPanelHeight;
  double lo = INFINITY, hi = -INFINITY;
  auto value = [&](double v) { return log_scale ? std::log10(v) : v; };
  for (const auto& s : series)
    for (double v : s.y)
      if (std::isfinite(value(v))) {
        lo = std::min(lo, value(v));
        hi = std::max(hi, value(v));
      }
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  if (log_scale) lo = std::floor(lo), hi = std::ceil(hi);
  if (hi - lo < 1e-12) lo -= 1.0, hi += 1.0;
  const double t_lo = t.front(), t_hi = std::max(t.back(), t.front() + 1e-9);
  auto px = [&](double x) { return x0 + (x - t_lo) / (t_hi - t_lo) * (x1 - x0); };
  auto py = [&](double y) { return y1 - (y - lo) / (hi - lo) * (y1 - y0); };
  // Grid and labels.
  const double ystep = log_scale ? std::max(1.0, std::ceil((hi - lo) / 6.0)) : nice_step(hi - lo, 5);
  for (double y = std::ceil(lo / ystep) * ystep; y <= hi + 1e-9 * ystep; y += ystep) {
    img.line(x0, py(y), x1, py(y), kGrid);
    const std::string label = log_scale ? "1e" + tick_text(y, 1.0) : tick_text(y, ystep);
    draw_text(img, x0 - 8 - text_width(label, kScale), int(py(y)) - text_height(kScale) / 2, label, kInk, kScale);
  }
  const double tstep = nice_step(t_hi - t_lo, 8);
  for (double x = std::ceil(t_lo / tstep) * tstep; x <= t_hi + 1e-9 * tstep; x += tstep) {
    img.line(px(x), y0, px(x), y1, kGrid);
    if (last) {
      const std::string label = tick_text(x, tstep);
      draw_text(img, int(px(x)) - text_width(label, kScale) / 2, y1 + 6, label, kInk, kScale);
    }
  }
  img.outline_rect(x0, y0, x1 - x0, y1 - y0, kInk);
  draw_text(img, x0, y0 - text_height(kScale) - 4, title, kInk, kScale);
  // Curves, then the legend at the right.
  for (size_t k = 0; k < series.size(); ++k) {
    const Rgb c = series[k].label == "total" ? kTotalColour : kColours[k % std::size(kColours)];
    const auto& y = series[k].y;
    for (size_t i = 1; i < y.size(); ++i) {
      const double a = value(y[i - 1]), b = value(y[i]);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      img.line(px(t[i - 1]), py(std::clamp(a, lo, hi)), px(t[i]), py(std::clamp(b, lo, hi)), c, 2);
    }
    const int ly = y0 + 10 + int(k) * (text_height(kScale) + 6);
    img.fill_rect(x1 + 14, ly + text_height(kScale) / 2 - 2, 24, 4, c);
    draw_text(img, x1 + 44, ly, series[k].label, kInk, kScale);
  }
}

}  // namespace

void write_simulate_plot(const dyn::SimulateResult& r, const std::filesystem::path& path) {
  const double deg = 180.0 / std::numbers::pi;
  std::vector<double> t;
  std::vector<Series> pointing{{"pointing", {}}};
  std::vector<Series> angles{{"roll", {}}, {"pitch", {}}, {"yaw", {}}};
  std::vector<Series> rates{{"w_x", {}}, {"w_y", {}}, {"w_z", {}}};
  // The total first, so the sources draw over it where one of them is the whole torque.
  std::vector<Series> torques{{source_name(Source::total), {}}};
  for (int k = 0; k + 1 < kSourceCount; ++k) torques.push_back({source_name(static_cast<Source>(k)), {}});
  for (const auto& row : r.rows) {
    t.push_back(row.state.t);
    pointing[0].y.push_back(row.pointing_error * deg);
    for (int a = 0; a < 3; ++a) angles[a].y.push_back(row.rpy[a] * deg);
    for (int a = 0; a < 3; ++a) rates[a].y.push_back(row.state.omega[a] * deg);
    torques[0].y.push_back(row.torque[kSourceCount - 1].norm());
    for (int k = 0; k + 1 < kSourceCount; ++k) torques[k + 1].y.push_back(row.torque[k].norm());
  }
  std::erase_if(torques, [](const Series& s) { return std::all_of(s.y.begin(), s.y.end(), [](double v) { return v == 0.0; }); });
  Image img(kWidth, kTop + 4 * kPanelHeight + 3 * kGap + 70, kWhite);
  draw_panel(img, kTop, "pointing error, deg", t, pointing, false, false);
  draw_panel(img, kTop + (kPanelHeight + kGap), "roll, pitch, yaw vs LVLH (3-2-1), deg", t, angles, false, false);
  draw_panel(img, kTop + 2 * (kPanelHeight + kGap), "body rate, deg/s", t, rates, false, false);
  draw_panel(img, kTop + 3 * (kPanelHeight + kGap), "|torque|, N m", t, torques, true, true);
  const std::string xlabel = "t, s";
  draw_text(img, (kLeft + kWidth - kRight - text_width(xlabel, kScale)) / 2, img.height() - text_height(kScale) - 8,
            xlabel, kInk, kScale);
  write_png(img, path);
}

}  // namespace facetray::cli
