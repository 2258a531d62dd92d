#include "core/coordination/extension_pieces.hpp"
#include "core/planning/team_coordination.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/coordination/loop_bound.hpp"
#include "core/coordination/team_tot.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/fallback_candidate.hpp"
#include "core/planning/per_vehicle.hpp"
#include "core/planning/vehicle_plan.hpp"

namespace cti {

namespace {

// Pieces per vehicle at most once loop counts are added (base paths included). The exact TOT
// solve grows with the square of a vehicle's pieces, and in large teams the bound (a sum of
// the others' lower bounds) passes counts that never win: at 100 vehicles a cap of 256 made
// the plan three times slower for the same theta*. Past the cap the plan says the optimum
// over loop counts is not certified.
constexpr int kMaxPiecesPerVehicle = 64;

// Offers every loop count that could still lower the team cost (loop_bound.hpp): a team cost
// reached over what is offered is the incumbent, and every count that passes the bound's test
// against it is added. The optimum over the model uses only passing counts (it costs no more
// than the incumbent), so one round suffices. What it takes from the network: each
// vehicle's three bound terms; the pieces it adds are sent with the others.
void offer_useful_loop_counts(const Scenario& s, TeamCoordination& tc,
                              const Deadline& deadline) {
  deadline.check("coordination functions");
  std::vector<CostParameters> costs;
  for (const VehicleSpec& v : s.vehicles) costs.push_back(cost_parameters(s, v));
  // Any team cost reached at a feasible time is an incumbent; the ends of the team-feasible
  // intervals are cheap to evaluate and, without w_F, hold the optimum itself.
  double incumbent = INFINITY;
  for (const Interval& iv : team_feasible_set(tc.functions))
    incumbent = std::min({incumbent, team_cost(tc.functions, iv.lo), team_cost(tc.functions, iv.hi)});
  if (!std::isfinite(incumbent)) return;
  const TeamCostBound bound(tc.functions, s.vehicles, costs);
  tc.consensus_bytes += 3 * sizeof(double) * s.vehicles.size();
  for (size_t i = 0; i < tc.functions.size(); ++i) {
    bool capped = false;
    tc.functions[i] = with_useful_loop_counts(tc.functions[i], i, s.vehicles[i], costs[i], bound, incumbent,
                                              kMaxPiecesPerVehicle, &capped);
    tc.loop_counts_capped = tc.loop_counts_capped || capped;
  }
}

// Alternatives are road-graph paths that share at most this share of their length with each
// candidate a vehicle has (planner.candidate_overlap, where that is below 1, rules instead).
constexpr double kAlternativeOverlap = 0.8;

// Appends to vehicle i's candidates up to k alternatives from its 4k best road-graph paths
// (candidate_paths.hpp) and their pieces to its function; the k best are often near-copies
// that fail at the same lethal radius or span the same times. Returns how many were added.
size_t add_alternatives(const Scenario& s, size_t i, const PlanningState& state, CandidateStage& stage,
                        const FlightEnvironment& env, const CoordinationOptions& o, TeamCoordination& tc) {
  const double overlap = s.planner.candidate_overlap < 1.0 ? s.planner.candidate_overlap : kAlternativeOverlap;
  std::vector<CandidatePath>& have = stage.candidates[i];
  const std::vector<CandidatePath> more =
      alternative_candidate_paths(stage.graph, static_cast<int>(i), s.planner.k, overlap, have, o.interrupt);
  if (more.empty()) return 0;
  std::vector<RejectedCandidate> rejected;
  const CoordinationFunction g = build_coordination_function(static_cast<int>(i), s.vehicles[i], state.vehicles[i],
                                                             state.time, more, cost_parameters(s, s.vehicles[i]),
                                                             env, o, &rejected);
  const int offset = static_cast<int>(have.size());
  have.insert(have.end(), more.begin(), more.end());
  std::vector<CoordinationPiece> pieces = tc.functions[i].pieces();
  for (CoordinationPiece p : g.pieces()) {
    p.candidate += offset;
    pieces.push_back(std::move(p));
  }
  for (RejectedCandidate r : rejected) {
    r.candidate += offset;
    tc.rejected[i].push_back(std::move(r));
  }
  tc.functions[i] = CoordinationFunction(tc.functions[i].vehicle(), tc.functions[i].t0(), std::move(pieces));
  return more.size();
}

// Loops of radius R come in steps of 2 pi R, which narrow speed ranges cannot bridge, and need
// a clear disc of diameter 2R. A loop of a larger radius reaches every time after a vehicle's
// earliest looped time, and a detour (path_detour.hpp) every time after its path's own
// interval. Candidate times, in order: the earliest time all could make with loops (where
// those fit), then the ends and middles of the vehicles' intervals and
// their earliest looped times, from the latest earliest time on (no team meets before it).
// At each, every path that cannot make it is offered with one loop sized to reach it, and a
// vehicle none of whose pieces then makes it offers its paths with a detour sized to it; the
// first time all can make is taken. One exchange per time tried:
// each vehicle's intervals the first time, then one bit.
void anchor_extensions(const Scenario& s, TeamCoordination& tc, const FlightEnvironment& env,
                       const Deadline& deadline, bool parallel) {
  constexpr const char* kStage = "coordination functions";
  constexpr size_t kTimesTried = 32;
  double earliest = -INFINITY;
  std::vector<double> times;
  // The earliest time every vehicle could make with loops of any radius, tried first.
  std::vector<Interval> common{{-INFINITY, INFINITY}};
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    std::vector<Interval> own = tc.functions[i].feasible_set();
    tc.consensus_bytes += sizeof(double) * (1 + 2 * own.size());
    earliest = std::max(earliest, own.front().lo);
    for (const Interval& iv : own) {
      times.push_back(iv.lo);
      if (std::isfinite(iv.hi)) times.push_back(iv.hi), times.push_back(0.5 * (iv.lo + iv.hi));
    }
    const double looped = earliest_looped_tot(tc.functions[i], s.vehicles[i]);
    times.push_back(looped);
    own.push_back({looped, INFINITY});
    common = intersect(common, merge_intervals(own));
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  times.erase(times.begin(), std::lower_bound(times.begin(), times.end(), earliest));
  if (times.size() > kTimesTried) times.resize(kTimesTried);
  if (!common.empty()) times.insert(times.begin(), common.front().lo);
  const auto covers = [](const CoordinationFunction& f, double theta) {
    for (const Interval& iv : f.feasible_set())
      if (iv.contains(theta)) return true;
    return false;
  };
  for (const double theta : times) {
    std::vector<CoordinationFunction> anchored = tc.functions;
    std::vector<char> made(s.vehicles.size(), 0);
    for_each_vehicle(s.vehicles.size(), [&](size_t i) {
      deadline.check(kStage, s.vehicles[i].id);
      // Every path that cannot make theta gets its sized loop, even where another path makes
      // it (the loop may be cheaper); detours only where no piece makes it.
      const CostParameters w = cost_parameters(s, s.vehicles[i]);
      anchored[i] = with_anchored_loops(anchored[i], s.vehicles[i], w, env, theta);
      if (!covers(anchored[i], theta)) anchored[i] = with_anchored_detours(anchored[i], s.vehicles[i], w, env, theta);
      made[i] = covers(anchored[i], theta) ? 1 : 0;
    }, parallel);
    tc.consensus_bytes += s.vehicles.size();
    if (std::all_of(made.begin(), made.end(), [](char m) { return m != 0; })) {
      tc.functions = std::move(anchored);
      return;
    }
  }
}

// With extension allowed every vehicle also offers its paths with loiter loops: they open
// its times upwards (a common TOT then exists even where the plain paths have none) and may
// be cheaper than a longer path. The loops are counted up to the earliest common time, the
// latest of the vehicles' earliest times, which a max-consensus round of one number per
// vehicle gives everyone. Where that leaves no common TOT, loops of other radii and detours
// sized to one (anchor_extensions). Extension pieces already offered are replaced.
void extend_paths(const Scenario& s, TeamCoordination& tc, const FlightEnvironment& env, const Deadline& deadline,
                  bool parallel) {
  double earliest = -INFINITY;
  for (const CoordinationFunction& f : tc.functions) {
    earliest = std::max(earliest, f.feasible_set().front().lo);
    tc.consensus_bytes += sizeof(double);
  }
  for_each_vehicle(s.vehicles.size(), [&](size_t i) {
    deadline.check("coordination functions", s.vehicles[i].id);
    tc.functions[i] = with_loiter_loops(tc.functions[i], s.vehicles[i], cost_parameters(s, s.vehicles[i]),
                                        env, earliest, CoordinationOptions{}.max_loops);
  }, parallel);
  tc.extended = true;
  if (team_feasible_set(tc.functions).empty()) anchor_extensions(s, tc, env, deadline, parallel);
}

// The searches of the plane that come last, with extension on and planner.fallback_search,
// where loops, detours and alternatives leave the team without a common TOT (see docs/planning.md,
// item 4): loiter routes, paths of the lengths the others' times need, then later team times.
// Returns, for the refusal, what was searched for the vehicles whose times still miss.
std::string search_for_timing(const Scenario& s, const PlanningState& state, CandidateStage& stage,
                              const FlightEnvironment& env, const Deadline& deadline, bool parallel,
                              TeamCoordination& tc) {
  constexpr const char* kStage = "coordination functions";
  // Expansions all of a vehicle's searches here may take together (two full searches): they
  // run where the team would otherwise be refused, and a refusal should not take minutes.
  constexpr std::size_t kExpansionsPerVehicle = 2 * kAutomaticSearchExpansions;
  std::vector<std::size_t> left(s.vehicles.size(), kExpansionsPerVehicle);
  // A vehicle whose times are bounded (no path of it has room for a loop) gets a
  // path through a loiter circle from the curvature-bounded search, and extension runs again.
  std::vector<LoiterRoute> routes(s.vehicles.size());
  if (team_feasible_set(tc.functions).empty() && s.planner.fallback_search) {
    for_each_vehicle(s.vehicles.size(), [&](size_t i) {
      if (std::isinf(tc.functions[i].feasible_set().back().hi)) return;
      const auto interrupt = [&] { deadline.check(kStage, s.vehicles[i].id); };
      routes[i] = add_loiter_route_candidate(s, static_cast<int>(i), state.vehicles[i], state.time, env,
                                             stage.candidates[i], tc.functions[i],
                                             interrupt, &left[i]);
    }, parallel);
    std::string routed;
    for (size_t i = 0; i < s.vehicles.size(); ++i)
      if (routes[i].found) routed += fmt::format("{}vehicle {}", routed.empty() ? "" : ", ", s.vehicles[i].id);
    if (!routed.empty()) {
      tc.notes += (tc.notes.empty() ? "" : "; ") +
                  ("no loop fitted on any path of " + routed + ": a path through a loiter circle from the curvature-bounded search");
      extend_paths(s, tc, env, deadline, parallel);
    }
  }
  // Still none: a vehicle whose times miss those the rest of the team shares (or, where the
  // rest share none, those of the vehicle that arrives latest at the earliest) gets paths whose
  // lengths reach them (add_timed_route_candidates; at most two rounds: the first may give the
  // rest a common time that a second round can then meet).
  std::vector<TimedRoute> timed(s.vehicles.size());
  const auto ask_for_lengths = [&](size_t i, const std::vector<Interval>& lengths) {
    const auto interrupt = [&] { deadline.check(kStage, s.vehicles[i].id); };
    timed[i].add(add_timed_route_candidates(s, static_cast<int>(i), state.vehicles[i], state.time, env, lengths,
                                            stage.candidates[i], tc.functions[i],
                                            interrupt, &left[i]));
  };
  for (int round = 0; round < 2 && team_feasible_set(tc.functions).empty() && s.planner.fallback_search; ++round) {
    std::vector<std::vector<Interval>> lengths(s.vehicles.size());
    // The vehicle whose earliest time is latest: no team arrives before it. Where the rest of
    // the team shares no time either, the others aim at its times.
    size_t latest = 0;
    for (size_t i = 1; i < s.vehicles.size(); ++i)
      if (tc.functions[i].feasible_set().front().lo > tc.functions[latest].feasible_set().front().lo) latest = i;
    for (size_t i = 0; i < s.vehicles.size(); ++i) {
      std::vector<Interval> others{{-INFINITY, INFINITY}};
      for (size_t j = 0; j < s.vehicles.size() && !others.empty(); ++j)
        if (j != i) others = intersect(others, tc.functions[j].feasible_set());
      if (others.empty() && i != latest) others = tc.functions[latest].feasible_set();
      if (others.empty() || !intersect(others, tc.functions[i].feasible_set()).empty()) continue;
      const VehicleSpec& v = s.vehicles[i];
      for (const Interval& iv : others) {
        const double lo = v.v_min * (iv.lo - state.time);
        const double hi = v.v_max * ((std::isfinite(iv.hi) ? iv.hi : 2.0 * iv.lo) - state.time);
        // No path is shorter than the straight line to the target.
        if (hi > lo && hi > (v.target - state.vehicles[i].position).norm()) lengths[i].push_back({std::max(lo, 0.0), hi});
      }
    }
    for_each_vehicle(s.vehicles.size(), [&](size_t i) {
      if (lengths[i].empty()) return;
      ask_for_lengths(i, lengths[i]);
    }, parallel);
    if (std::any_of(timed.begin(), timed.end(), [](const TimedRoute& r) { return r.found > 0; }))
      extend_paths(s, tc, env, deadline, parallel);
  }
  // Still none: later times, which every vehicle may need a longer path for: 1.25 to 2 times
  // the latest earliest time, each with a window of 1 %; every vehicle that cannot make it is
  // asked for a path of that length.
  for (int step = 1; step <= 4 && team_feasible_set(tc.functions).empty() && s.planner.fallback_search; ++step) {
    double earliest = -INFINITY;
    for (const CoordinationFunction& f : tc.functions) earliest = std::max(earliest, f.feasible_set().front().lo);
    const double lo_t = state.time + (1.0 + 0.25 * step) * (earliest - state.time), hi_t = lo_t + 0.01 * (lo_t - state.time);
    const std::vector<Interval> window{{lo_t, hi_t}};
    for_each_vehicle(s.vehicles.size(), [&](size_t i) {
      if (!intersect(window, tc.functions[i].feasible_set()).empty()) return;
      const VehicleSpec& v = s.vehicles[i];
      const std::vector<Interval> lengths{{v.v_min * (lo_t - state.time), v.v_max * (hi_t - state.time)}};
      ask_for_lengths(i, lengths);
    }, parallel);
  }
  {
    std::string routed;
    for (size_t i = 0; i < s.vehicles.size(); ++i)
      if (timed[i].found > 0) routed += fmt::format("{}vehicle {}", routed.empty() ? "" : ", ", s.vehicles[i].id);
    if (!routed.empty())
      tc.notes += (tc.notes.empty() ? "" : "; ") +
                  ("no path, loop or detour of " + routed + " met the team's times: paths of the lengths "
                   "that do, from the curvature-bounded search");
  }
  if (team_feasible_set(tc.functions).empty()) {
      std::string searched;
      for (size_t i = 0; i < s.vehicles.size(); ++i)
        if (timed[i].ran && timed[i].found == 0)  // the vehicles whose times missed the others
          searched += fmt::format("{}{} ({} loiter circle(s), {} search(es) for a length{}, {} waypoint(s) tried)",
                                  searched.empty() ? "" : ", ", s.vehicles[i].id, routes[i].circles_tried,
                                  timed[i].searches,
                                  timed[i].over_budget ? " stopped at their expansion budget, not a proof that none exists"
                                                       : "",
                                  timed[i].waypoints_tried);
    return searched;
  }
  return {};
}

}  // namespace

TeamCoordination build_team_coordination(const Scenario& s, const PlanningState& state, CandidateStage& stage,
                                         const Deadline& deadline) {
  constexpr const char* kStage = "coordination functions";
  const FlightEnvironment env = flight_environment(s, stage.graph.known_threats());
  const bool parallel = worth_parallel(s.vehicles.size(), stage.graph.known_threats().size());
  TeamCoordination tc;
  tc.rejected.assign(s.vehicles.size(), {});
  CoordinationOptions o;
  o.allow_lethal_crossing = s.planner.allow_lethal_crossing;
  // Vehicles in parallel; they share the exposure cache, whose values do not depend on who
  // computed them first.
  tc.functions.resize(s.vehicles.size());
  for_each_vehicle(s.vehicles.size(), [&](size_t i) {
    CoordinationOptions own = o;
    own.interrupt = [&] { deadline.check(kStage, s.vehicles[i].id); };
    tc.functions[i] = build_coordination_function(
        static_cast<int>(i), s.vehicles[i], state.vehicles[i], state.time, stage.candidates[i],
        cost_parameters(s, s.vehicles[i]), env, own, &tc.rejected[i]);
  }, parallel);
  // The fallback search for vehicles left without a safe candidate (in parallel, each into
  // its own candidate list); alternatives to its candidates for a vehicle the search cannot
  // help (off, or nothing found). Both are last resorts: a vehicle with a safe candidate keeps
  // the plan it had without them.
  const auto own_options = [&](size_t i) {
    CoordinationOptions own = o;
    own.interrupt = [&, i] { deadline.check(kStage, s.vehicles[i].id); };
    return own;
  };
  tc.fallback.assign(s.vehicles.size(), {});
  for_each_vehicle(s.vehicles.size(), [&](size_t i) {
    if (!tc.functions[i].pieces().empty()) return;
    const auto interrupt = [&] { deadline.check(kStage, s.vehicles[i].id); };
    tc.fallback[i] = add_fallback_candidate(s, static_cast<int>(i), state.vehicles[i], state.time, env,
                                            stage.candidates[i], tc.functions[i],
                                            interrupt);
    if (tc.functions[i].pieces().empty()) add_alternatives(s, i, state, stage, env, own_options(i), tc);
  }, parallel);
  std::string no_safe, searched;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    if (tc.fallback[i].ran && tc.fallback[i].report.found)
      searched += fmt::format("{}vehicle {}", searched.empty() ? "" : ", ", s.vehicles[i].id);
    if (!tc.functions[i].pieces().empty()) continue;
    no_safe += (no_safe.empty() ? "" : "; ") + no_safe_path_message(s, static_cast<int>(i), tc.rejected[i], tc.fallback[i]);
  }
  if (!no_safe.empty()) throw PlanningError(no_safe);
  if (!searched.empty())
    tc.notes = "no road-graph candidate could be flown safely by " + searched +
               ": a path found by the curvature-bounded search of the plane";
  std::vector<std::string> names;
  for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
  const double overlap = s.planner.candidate_overlap < 1.0 ? s.planner.candidate_overlap : kAlternativeOverlap;
  // Where no common TOT is found otherwise, every vehicle offers alternatives to its
  // candidates, which span other times, and extension is tried again on them.
  const auto add_alternatives_to_all = [&] {
    for_each_vehicle(s.vehicles.size(), [&](size_t i) { add_alternatives(s, i, state, stage, env, own_options(i), tc); },
                     parallel);
    tc.notes += fmt::format("{}no common TOT over the k best candidates{}: alternatives to them (road-graph paths sharing "
                            "at most {:g} % of their length with each) were added",
                            tc.notes.empty() ? "" : "; ", s.planner.allow_extension ? " and their extensions" : "",
                            100.0 * overlap);
  };
  const bool feasible = !team_feasible_set(tc.functions).empty();
  if (!s.planner.allow_extension) {
    if (!feasible) {
      add_alternatives_to_all();
      if (team_feasible_set(tc.functions).empty())
        throw PlanningError(describe_infeasibility(tc.functions, names) +
                            " (set planner.allow_extension: true to let vehicles lengthen their paths with loiter loops "
                            "or detours)");
    }
    return tc;
  }
  if (!feasible) tc.notes += (tc.notes.empty() ? "" : "; ") + ("extension needed: " + describe_infeasibility(tc.functions, names));
  extend_paths(s, tc, env, deadline, parallel);
  if (team_feasible_set(tc.functions).empty()) {
    add_alternatives_to_all();
    extend_paths(s, tc, env, deadline, parallel);
  }
  const std::string timing_searched =
      s.planner.fallback_search ? search_for_timing(s, state, stage, env, deadline, parallel, tc) : std::string();
  if (team_feasible_set(tc.functions).empty()) {
    const std::string still = describe_infeasibility(tc.functions, names);
    throw PlanningError(still + "; with planner.allow_extension on, no loiter loop or detour fits where it is needed "
                        "(inside the field, outside every lethal radius by planner.clearance_margin and outside twice "
                        "the target's capture radius)" +
                        (timing_searched.empty() ? std::string()
                                                 : ", and the curvature-bounded search found no path through a clear "
                                                   "loiter circle, and none of a length that meets the others, for " +
                                                       timing_searched));
  }
  offer_useful_loop_counts(s, tc, deadline);
  if (tc.loop_counts_capped)
    tc.notes += (tc.notes.empty() ? "" : "; ") +
                fmt::format("loop counts capped at {} pieces per vehicle: the optimum over loop counts is not certified",
                            kMaxPiecesPerVehicle);
  return tc;
}

std::vector<VehiclePlan> realise_team(const Scenario& s, const PlanningState& state,
                                      const std::vector<CoordinationFunction>& functions,
                                      const std::vector<int>& pieces, double theta,
                                      const Deadline& deadline) {
  std::vector<VehiclePlan> out;
  for (size_t i = 0; i < functions.size(); ++i) {
    deadline.check("trajectories", s.vehicles[i].id);
    const int p = pieces[i];
    if (p < 0 || static_cast<size_t>(p) >= functions[i].pieces().size())
      throw PlanningError(fmt::format("vehicle {} has no feasible piece at theta = {:.9g} s", s.vehicles[i].id, theta));
    out.push_back(realise_piece(s, static_cast<int>(i), state.time, functions[i].pieces()[p], theta));
  }
  return out;
}

}  // namespace cti
