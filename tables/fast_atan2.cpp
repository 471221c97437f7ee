// The SIMD constants of tables/fast_atan2.hpp, both lanes equal, from the header's scalar constants.
#include "tables/fast_atan2.hpp"

#if FACETRAY_SSE2
namespace facetray::detail {

#define FACETRAY_LANES(c) {c, c}
alignas(16) const double kAtanLanes[kLanes][2] = {
    FACETRAY_LANES(kAtanCoef[0]), FACETRAY_LANES(kAtanCoef[1]), FACETRAY_LANES(kAtanCoef[2]),
    FACETRAY_LANES(kAtanCoef[3]), FACETRAY_LANES(kAtanCoef[4]), FACETRAY_LANES(kAtanCoef[5]),
    FACETRAY_LANES(kAtanCoef[6]), FACETRAY_LANES(kAtanCoef[7]), FACETRAY_LANES(kAtanCoef[8]),
    FACETRAY_LANES(kTanPi8),      FACETRAY_LANES(kTiny),        FACETRAY_LANES(kPi4),
    FACETRAY_LANES(kPi2),         FACETRAY_LANES(kPi),          FACETRAY_LANES(1.0),
    FACETRAY_LANES(-0.0)};
#undef FACETRAY_LANES

}  // namespace facetray::detail
#endif
