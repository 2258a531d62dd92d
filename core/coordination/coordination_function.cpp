#include "core/coordination/coordination_function.hpp"

#include "core/coordination/extension_pieces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>


namespace cti {

std::vector<Interval> merge_intervals(std::vector<Interval> v) {
  std::sort(v.begin(), v.end(), [](const Interval& x, const Interval& y) {
    return x.lo < y.lo || (x.lo == y.lo && x.hi < y.hi);
  });
  std::vector<Interval> out;
  for (const Interval& i : v) {
    if (!out.empty() && i.lo <= out.back().hi) out.back().hi = std::max(out.back().hi, i.hi);
    else out.push_back(i);
  }
  return out;
}

std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  std::vector<Interval> out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].lo, b[j].lo), hi = std::min(a[i].hi, b[j].hi);
    if (lo <= hi) out.push_back({lo, hi});
    (a[i].hi < b[j].hi) ? ++i : ++j;
  }
  return out;
}

CoordinationFunction::CoordinationFunction(int vehicle, double t0,
                                           std::vector<CoordinationPiece> pieces)
    : vehicle_(vehicle), t0_(t0), pieces_(std::move(pieces)) {
  for (const CoordinationPiece& p : pieces_) {
    if (!(p.tot_min > t0) || !(p.tot_max >= p.tot_min) || !std::isfinite(p.a) ||
        !std::isfinite(p.b) || !std::isfinite(p.c))
      throw std::invalid_argument("CoordinationFunction: a piece has an empty interval or non-finite cost");
  }
}

double CoordinationFunction::operator()(double theta) const {
  const int p = active_piece(theta);
  return p < 0 ? std::numeric_limits<double>::infinity() : pieces_[p].cost(theta, t0_);
}

int CoordinationFunction::active_piece(double theta) const {
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const CoordinationPiece& p = pieces_[i];
    if (theta < p.tot_min || theta > p.tot_max) continue;
    const double c = p.cost(theta, t0_);
    if (c < best_cost) best_cost = c, best = static_cast<int>(i);
  }
  return best;
}

std::vector<Interval> CoordinationFunction::feasible_set() const {
  std::vector<Interval> v;
  for (const CoordinationPiece& p : pieces_) v.push_back({p.tot_min, p.tot_max});
  return merge_intervals(v);
}

namespace {

// The closed form of a flown path of length L and exposure E (see the header).
void set_closed_form(CoordinationPiece& p, const VehicleSpec& spec, const CostParameters& w,
                     double t0, double L, double E) {
  p.length = L;
  p.exposure = E;
  p.tot_min = t0 + L / spec.v_max;
  p.tot_max = t0 + L / spec.v_min;
  p.a = w.w_L * L;
  p.b = w.w_T * E * w.v_ref / L;
  p.c = w.w_F * L * L * L / (w.v_ref * w.v_ref);
}

}  // namespace

CoordinationPiece path_piece(int candidate, const VehicleSpec& spec, const CostParameters& w, double t0,
                             std::shared_ptr<const FlownPath> flown) {
  CoordinationPiece p;
  p.candidate = candidate;
  set_closed_form(p, spec, w, t0, flown->length, flown->exposure);
  p.flown = std::move(flown);
  return p;
}

CoordinationPiece looped_piece(const CoordinationPiece& p, const VehicleSpec& spec, const CostParameters& w,
                               double t0, const LoiterLoop& loop, int loops) {
  CoordinationPiece x = p;
  set_closed_form(x, spec, w, t0, p.length + loops * loop.length, p.exposure + loops * loop.exposure);
  x.extension = true;
  x.loops = loops;
  x.loop = loop;
  return x;
}






CoordinationFunction build_coordination_function(int vehicle, const VehicleSpec& spec,
                                                 const VehicleState& state, double t0,
                                                 const std::vector<CandidatePath>& candidates,
                                                 const CostParameters& w,
                                                 const FlightEnvironment& env,
                                                 const CoordinationOptions& options,
                                                 std::vector<RejectedCandidate>* rejected) {
  std::vector<CoordinationPiece> pieces;
  auto reject = [rejected](size_t ci, std::string why) {
    if (rejected != nullptr) rejected->push_back({static_cast<int>(ci), std::move(why)});
  };
  for (size_t ci = 0; ci < candidates.size(); ++ci) {
    if (options.interrupt) options.interrupt();
    const CandidatePath& cand = candidates[ci];
    if (cand.waypoints.size() < 2) {
      reject(ci, "fewer than two waypoints");
      continue;
    }
    auto fp = std::make_shared<const FlownPath>(flown_path_for(spec, state, cand.waypoints, w, env));
    if (!fp->flyable) {
      reject(ci, "cannot be flown: " + fp->message);
      continue;
    }
    // Arrival is the closest approach inside the target's capture radius: a path that passes
    // by the target that close before its end would arrive there, early, whatever its speed.
    // Such a path is cut short: from its last waypoint before the pass straight to the target
    // (the latest cut whose flown path arrives on time and stays clear).
    const double capture = capture_radius_of(spec, env);
    const auto ahead_of_end = [&](const FlownPath& f) {
      return capture > 0.0 ? remaining_at_first_capture(f.segments, spec.target, capture) : 0.0;
    };
    const auto early = [&](const FlownPath& f) { return ahead_of_end(f) > 1e-9 * f.length; };
    if (const double ahead = ahead_of_end(*fp); ahead > 1e-9 * fp->length) {
      std::shared_ptr<const FlownPath> cut;
      // waypoints[0 .. j] and then the target, for j = n - 3 down to 0 (n - 2 is the path itself).
      for (int j = static_cast<int>(cand.waypoints.size()) - 3; j >= 0 && !cut; --j) {
        std::vector<Vec2> wps(cand.waypoints.begin(), cand.waypoints.begin() + j + 1);
        wps.push_back(cand.waypoints.back());
        auto f = std::make_shared<const FlownPath>(flown_path_for(spec, state, wps, w, env));
        if (f->flyable && f->length > 0.0 && !early(*f) && (f->inside_field || !env.keep_in_field) &&
            (f->clearance >= env.clearance_margin || options.allow_lethal_crossing))
          cut = f;
      }
      if (!cut) {
        reject(ci, fmt::format("the flown path passes within the target's capture radius ({:.6g} m) {:.6g} m before "
                               "its end, so the vehicle would count as arrived early, and no shortcut to the target "
                               "is clear", capture, ahead));
        continue;
      }
      fp = cut;
    }
    if (fp->clearance < env.clearance_margin && !options.allow_lethal_crossing) {
      reject(ci, fp->clearance < 0.0
                     ? fmt::format("the flown path enters the lethal radius of threat {} by {:.6g} m",
                                   fp->nearest_threat, -fp->clearance)
                     : fmt::format("the flown path passes {:.6g} m outside the lethal radius of threat {}, "
                                   "less than planner.clearance_margin = {:.6g} m",
                                   fp->clearance, fp->nearest_threat, env.clearance_margin));
      continue;
    }
    if (!fp->inside_field && env.keep_in_field) {
      reject(ci, "the flown path leaves the field (planner.allow_leaving_field: true would allow it)");
      continue;
    }
    if (!(fp->length > 0.0)) {
      reject(ci, "the flown path has no length");
      continue;
    }
    pieces.push_back(path_piece(static_cast<int>(ci), spec, w, t0, fp));
  }
  CoordinationFunction f(vehicle, t0, std::move(pieces));
  return options.with_extension
             ? with_loiter_loops(f, spec, w, env, options.extension_reference_tot, options.max_loops)
             : f;
}




}  // namespace cti
