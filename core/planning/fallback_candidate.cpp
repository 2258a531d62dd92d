#include "core/planning/fallback_candidate.hpp"

#include <fmt/format.h>

#include <memory>

namespace cti {

FallbackSearch add_fallback_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                      CoordinationFunction& f, const std::function<void()>& interrupt) {
  FallbackSearch out;
  if (!f.pieces().empty() || !s.planner.fallback_search) return out;
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  const CostParameters w = cost_parameters(s, spec);
  CurvatureSearchOptions o;
  o.radius = spec.v_max / spec.psi_dot_max;
  o.clearance_margin = env.clearance_margin;
  o.w_L = w.w_L + w.w_F;  // the road graph's edge weight at v_ref
  o.w_T = w.w_T;
  o.capture_radius = s.capture_radius_of(spec);
  o.keep_in_field = env.keep_in_field;
  o.interrupt = interrupt;
  CurvatureSearchResult r = search_curvature_bounded_path(state.position, state.heading, spec.target,
                                                          flight_field(env.field, state.position, state.heading, o.radius),
                                                          *env.exposure_cache, o);
  out.ran = true;
  out.report = r.report;
  if (!r.report.found) return out;
  auto flown = std::make_shared<const FlownPath>(std::move(r.path));
  CandidatePath c;
  c.waypoints = flown->waypoints;
  c.length = flown->length;
  c.exposure = flown->exposure;
  c.cost = (w.w_L + w.w_F) * flown->length + w.w_T * flown->exposure;
  c.from_search = true;
  candidates.push_back(std::move(c));
  std::vector<CoordinationPiece> pieces = f.pieces();
  pieces.push_back(path_piece(static_cast<int>(candidates.size() - 1), spec, w, t0, std::move(flown)));
  f = CoordinationFunction(f.vehicle(), f.t0(), std::move(pieces));
  return out;
}

std::string no_safe_path_message(const Scenario& s, int vehicle, const std::vector<RejectedCandidate>& rejected,
                                 const FallbackSearch& search) {
  const VehicleSpec& spec = s.vehicles[static_cast<size_t>(vehicle)];
  std::string why;
  for (const RejectedCandidate& r : rejected)
    why += fmt::format("{}candidate {}: {}", why.empty() ? "" : "; ", r.candidate, r.why);
  std::string out = fmt::format("vehicle {} has no safe path: no candidate path it can fly safely ({})", spec.id,
                                why.empty() ? "no candidate path at all" : why);
  if (search.ran) {
    out += search.report.exhausted
               ? fmt::format(", and a curvature-bounded search of the plane ({}) found none", search.report.resolution())
               : fmt::format(", and a curvature-bounded search of the plane ({}) stopped after {} expansions without "
                             "one (not a proof that none exists)",
                             search.report.resolution(), search.report.expansions);
    out += "; a larger field, a lower v_max, smaller or fewer lethal radii, a smaller planner.clearance_margin";
    out += s.planner.allow_leaving_field ? "" : ", planner.allow_leaving_field: true";
    out += " or planner.allow_lethal_crossing: true would help";
  } else if (!s.planner.fallback_search) {
    out += " (planner.fallback_search: true searches the plane for one";
    out += s.planner.allow_lethal_crossing ? ")" : "; planner.allow_lethal_crossing: true plans through lethal radii, flagged)";
  }
  return out;
}

}  // namespace cti
