#pragma once
// The complete fallback for a vehicle none of whose road-graph candidates can be flown safely:
// a curvature-bounded search of the plane from its state to its target
// (core/trajectory/curvature_search.hpp). What it finds becomes one more candidate, costed
// and flown like the others; when it finds nothing the refusal says at what resolution.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/model/scenario.hpp"
#include "core/threats/threat_grid.hpp"
#include "core/trajectory/curvature_search.hpp"

namespace cti {

struct FallbackSearch {
  bool ran = false;
  CurvatureSearchReport report;
};

// Runs the search for vehicle `vehicle` when `f` has no piece and the scenario allows it
// (planner.fallback_search). A path found is appended to `candidates` (no road-graph
// vertices) and its piece to `f`, with that candidate's index. `interrupt` is polled.
FallbackSearch add_fallback_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                      CoordinationFunction& f, const std::function<void()>& interrupt = {});

// The loiter circles a route can go through: circles of `radius` inside `field`, clear of
// every lethal radius by `clearance_margin` and of the target by `keep_away`, sampled every
// quarter radius (at most 96 x 96 centres), at most `most` centres at least 2 radius apart,
// those with the shortest start-centre-target detour first; each centre both ways round.
std::vector<TangentGoal> loiter_circles(const Vec2& start, const Vec2& target, const Rect& field,
                                        const ThreatGrid& grid, double radius, double clearance_margin,
                                        double keep_away, std::size_t most);

struct LoiterRoute {
  bool ran = false;
  bool found = false;
  int circles_tried = 0;
  TangentGoal circle;  // when found
};

// For a vehicle that cannot arrive as late as the team needs (none of its paths has room for
// a loop or a detour): a path from its state to its target through a loiter circle, searched
// as the fallback is (to the circle, joining it tangentially, then on to the target). The
// circle then sits on the path's straight part, where the loiter loops go, so the vehicle can
// arrive at any later time its loops reach. Runs when planner.fallback_search and
// planner.allow_extension are on; what it finds is appended as for add_fallback_candidate.
// `expansions_left`, when given, is a budget of search expansions shared with other calls:
// the searches stop when it is spent, and what they use is taken from it.
LoiterRoute add_loiter_route_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                       const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                       CoordinationFunction& f, const std::function<void()>& interrupt = {},
                                       std::size_t* expansions_left = nullptr);

struct TimedRoute {
  bool ran = false;
  int found = 0;           // routes added
  int searches = 0;        // searches for a path of a wanted length
  bool over_budget = false;  // a search stopped at its budget (its own or the shared one): "none" is then no proof
  int waypoints_tried = 0;

  // This and a later call's report together.
  void add(const TimedRoute& r) {
    ran = ran || r.ran;
    found += r.found;
    searches += r.searches;
    over_budget = over_budget || r.over_budget;
    waypoints_tried += r.waypoints_tried;
  }
};

// For a vehicle none of whose paths, loops or detours reaches a time the rest of the team can
// make: paths whose lengths fall in `lengths` (the lengths that reach such a time within its
// speed range). First the curvature-bounded search asked for a path of such a length
// (CurvatureSearchOptions::min_length, max_length), for up to three of the intervals, the
// shortest first, which share the budget by deepening (rounds of 25,000, 100,000 and 300,000
// expansions for each interval still open; once one is found, only shorter ones go on,
// nearest to it first); where it finds none, paths through one waypoint, searched as the fallback
// is (to the waypoint, then on from the heading it arrives with), whose lengths are at most
// an interval's end (loops and detours may lengthen them further). Waypoints come from a 24 x 24
// grid over the field, clear of the lethal radii, those whose start-waypoint-target polyline
// is nearest to a wanted length first; at most 48 are tried (each leg on a budget of 20,000
// expansions) and at most 3 routes kept, appended as for add_fallback_candidate. Runs when
// planner.fallback_search is on.
TimedRoute add_timed_route_candidates(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, const std::vector<Interval>& lengths,
                                      std::vector<CandidatePath>& candidates, CoordinationFunction& f,
                                      const std::function<void()>& interrupt = {},
                                      std::size_t* expansions_left = nullptr);

// Why vehicle `vehicle` has no safe path: its candidates' reasons and, when the search ran,
// what it searched; then what would help.
std::string no_safe_path_message(const Scenario& s, int vehicle, const std::vector<RejectedCandidate>& rejected,
                                 const FallbackSearch& search);

}  // namespace cti
