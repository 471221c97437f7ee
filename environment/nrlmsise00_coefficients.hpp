#pragma once
// Internal: the published NRLMSISE-00 coefficient tables (environment/nrlmsise00_coefficients.cpp). Only the
// model (environment/nrlmsise00*.cpp) and its tests include this header; users call environment/nrlmsise00.hpp.
//
// Indices are 0-based: p[k] here is P(k+1) of the NRL Fortran release and p[k] of Brodowski's C port, so the
// model's comments and the reference code can be read side by side.
#include <array>

namespace facetray::env::nrlmsise_data {

using Globe = std::array<double, 150>;  // one parameter set of globe7 (the thermosphere's G(L) expansion)
using Lower = std::array<double, 100>;  // one parameter set of glob7s (its lower-atmosphere version)

extern const Globe pt;                                   // exospheric temperature TINF
extern const std::array<Globe, 9> pd;                    // He, O, N2, TLB, O2, Ar, H, N, hot O (in that order)
extern const Globe ps;                                   // temperature-gradient parameter S
extern const std::array<std::array<double, 25>, 2> pdl;  // turbopause / chemistry (TURBO)
extern const std::array<double, 10> ptm;                 // lower boundary (LOWER7)
extern const std::array<std::array<double, 10>, 8> pdm;  // per species: He, O, N2, O2, Ar, H, N, hot O
extern const std::array<Lower, 4> ptl;                   // node temperatures TN1(2..5)
extern const std::array<Lower, 10> pma;                  // TN2, TN3 node temperatures and end gradients
extern const std::array<double, 100> sam;                // semiannual multipliers (published, unused)
extern const std::array<double, 10> pavgm;               // middle-atmosphere averages

// Rows of pd, named.
inline constexpr int kPdHe = 0, kPdO = 1, kPdN2 = 2, kPdTlb = 3, kPdO2 = 4, kPdAr = 5, kPdH = 6, kPdN = 7, kPdHotO = 8;
// Rows of pdm, named.
inline constexpr int kPdmHe = 0, kPdmO = 1, kPdmN2 = 2, kPdmO2 = 3, kPdmAr = 4, kPdmH = 5, kPdmN = 6, kPdmHotO = 7;

}  // namespace facetray::env::nrlmsise_data
