#pragma once
// The ranges of input cti accepts. Each value alone may be valid beyond them, but planning
// would then lose all precision (coordinates 1e300 apart), overflow (a cost of 1e300 times an
// exposure), or need memory and time out of proportion to the input (a simulation of 10^12
// samples, 10^6 candidate paths). Inputs beyond a limit are rejected up front (exit 2), and the
// message names the limit. Lengths are relative to the field's diagonal D where that is what
// the numerics care about.
#include <cstddef>

namespace cti::limits {

constexpr double kMinFieldSide = 1e-3;  // m
constexpr double kMaxFieldSide = 1e7;   // m: 10,000 km, far beyond a planar local frame
// A threat may lie outside the field (it still costs exposure inside), but within this many
// diagonals of it; lethal radii, sensor ranges, capture radii and margins are capped likewise.
constexpr double kMaxReachDiagonals = 1e3;
constexpr double kMinSpeed = 1e-6;  // m/s
constexpr double kMaxSpeed = 1e6;   // m/s
// The turn radius v / psi_dot_max, from v_min / psi_dot_max up to v_max / psi_dot_max.
constexpr double kMinTurnRadiusDiagonals = 1e-9;
constexpr double kMaxTurnRadiusDiagonals = 1e3;
constexpr double kMaxStrength = 1e12;  // threat strength
// Each of w_L, w_T, w_F. w_T balances exposures that fall as 1/d^4, so fields of 100 km need
// w_T of 1e15 and more; 1e100 keeps every cost finite with every other limit at its worst.
constexpr double kMaxWeight = 1e100;
constexpr int kMaxK = 1000;            // planner.k: candidate paths per vehicle
constexpr int kMaxM = 1000;            // planner.m: graph vertices joined to each start and target
constexpr double kMinGlRelTol = 1e-12; // planner.gl_rel_tol (adaptive quadrature)
constexpr double kMaxTimeBudget = 1e7; // s, planner.time_budget_s
// Vehicle samples a simulation records: vehicles x time_limit x control_rate_hz (about 100
// bytes each, so at most about 1 GB).
constexpr double kMaxSimulationSamples = 1e7;
constexpr double kMaxVehicles = 10000;
// Generated scenarios and experiment files.
constexpr long kMaxGeneratedThreats = 1000000;
constexpr size_t kMaxExperimentCases = 100000;

}  // namespace cti::limits
