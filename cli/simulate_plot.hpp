#pragma once
// `simulate --plot`: the run's attitude, body rates and torques against time in one PNG (docs/simulate.md).
#include <filesystem>

#include "dynamics/simulation.hpp"

namespace facetray::cli {

// Four stacked panels sharing the time axis: the pointing error (deg); roll, pitch, yaw vs LVLH (deg); the body
// rates (deg/s); |T| of the total (grey) and of each source that is not zero throughout (N m, log scale).
// Written atomically.
void write_simulate_plot(const dyn::SimulateResult& r, const std::filesystem::path& path);

}  // namespace facetray::cli
