#pragma once
// Extension: the pieces that let a vehicle arrive later than its paths alone allow, when the
// team has no common time over target otherwise. Each is an exact piece like the others: the
// same flown path with loiter loops (a length of 2 pi r n and n loops' exposure more), or a
// path lengthened by a detour or an added waypoint.
#include "core/coordination/coordination_function.hpp"

namespace cti {

// f's own pieces (extension pieces dropped) plus, for each, the same flown path with its least
// exposed loiter loop flown n = 1 .. N times, N enough to reach reference_tot at v_min (plus
// one; 1 when reference_tot is NaN), at most max_loops. No flown path is rebuilt.
CoordinationFunction with_loiter_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                       const CostParameters& cost, const FlightEnvironment& env,
                                       double reference_tot, int max_loops);

// Extension pieces per path of f, sized so that their intervals reach theta: the path with
// n loiter loops whose radius (at least R = v_max / psi_dot_max) makes its length
// v_min (theta - t0), for n = 1 (the widest loop) and for the most loops that still have a
// radius >= R (the narrowest); when even one loop needs a radius below R, one loop of radius
// R flown at (L + 2 pi R) / (theta - t0). Exact pieces like the others; a path whose loops
// cannot reach theta within the speed range, or have no clear site, gets none.
CoordinationFunction with_anchored_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                         const CostParameters& cost, const FlightEnvironment& env,
                                         double theta);

// One more extension piece for each of the (at most three) paths of f that cannot reach
// theta and need the least lengthening: the path with the least exposed detour
// (path_detour.hpp) that makes its length v_min (theta - t0), up to 1e-9 of the speed range,
// so that theta is the slow end of the piece's interval; where no bulge fits on a straight
// part, the path with one waypoint added off a leg (or a corner pushed out) far enough that
// its flown length lets it make theta within the speed range. Paths that reach theta
// already, or would need to fly faster than v_max, get none; nor do paths where no site is clear.
CoordinationFunction with_anchored_detours(const CoordinationFunction& f, const VehicleSpec& spec,
                                           const CostParameters& cost, const FlightEnvironment& env,
                                           double theta);

// The earliest time a vehicle can make with some loop: t0 + (L + 2 pi R) / v_max for its
// shortest flown path; every later time is then reachable by a loop of a larger radius.
double earliest_looped_tot(const CoordinationFunction& f, const VehicleSpec& spec);

}  // namespace cti
