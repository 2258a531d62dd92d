#include "core/coordination/coordination_function.hpp"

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

// A loop must not pass through the target's capture radius (twice it, for tracking error):
// the vehicle would count as arrived there, before its time.
double capture_radius_of(const VehicleSpec& spec, const FlightEnvironment& env) {
  return spec.capture_radius > 0.0 ? spec.capture_radius : env.default_capture_radius;
}

KeepAway target_keep_away(const VehicleSpec& spec, const FlightEnvironment& env) {
  return {spec.target, 2.0 * capture_radius_of(spec, env)};
}

// The geometry options of this vehicle's flown paths, loops and detours in `env`: its largest
// turn radius, the exposure settings, the clearance margin and the field rule.
FlownPathOptions flown_path_options(const VehicleSpec& spec, const FlightEnvironment& env) {
  FlownPathOptions o;
  o.radius = spec.v_max / spec.psi_dot_max;
  o.distance_floor = env.distance_floor;
  o.arc_rel_tol = env.arc_rel_tol;
  o.tail_tol = env.tail_tol;
  o.clearance_margin = env.clearance_margin;
  o.keep_in_field = env.keep_in_field;
  o.transition = env.transition;
  o.joint_fit = env.joint_fit;
  o.corner_fits = env.corner_fits;
  return o;
}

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

double earliest_looped_tot(const CoordinationFunction& f, const VehicleSpec& spec) {
  double best = std::numeric_limits<double>::infinity();
  const double R = spec.v_max / spec.psi_dot_max;
  for (const CoordinationPiece& p : f.pieces())
    if (!p.extension) best = std::min(best, f.t0() + (p.length + 2.0 * M_PI * R) / spec.v_max);
  return best;
}

CoordinationFunction with_anchored_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                         const CostParameters& w, const FlightEnvironment& env,
                                         double theta) {
  const double t0 = f.t0(), tau = theta - t0;
  const double R = spec.v_max / spec.psi_dot_max;
  const FlownPathOptions lo = flown_path_options(spec, env);
  std::vector<CoordinationPiece> pieces = f.pieces();
  for (const CoordinationPiece& p : f.pieces()) {
    if (p.extension || !p.flown || p.tot_max >= theta) continue;
    // Slowest first: the loops that make the length v_min tau. One loop of the radius that
    // does it needs the widest clear disc; n loops of radius just above R the narrowest.
    const double extra = spec.v_min * tau - p.length;
    const int most = std::max(1, static_cast<int>(std::floor(extra / (2.0 * M_PI * R))));
    for (const int n : {most, 1}) {
      const double radius = std::max(extra / (2.0 * M_PI * n), R);
      if ((p.length + 2.0 * M_PI * radius * n) / tau > spec.v_max) continue;
      const std::optional<LoiterLoop> loop = best_loiter_loop(*p.flown, *env.threats, env.field, lo, radius,
                                                              target_keep_away(spec, env), env.exposure_cache.get());
      if (loop) pieces.push_back(looped_piece(p, spec, w, t0, *loop, n));
      if (most == 1) break;
    }
  }
  return CoordinationFunction(f.vehicle(), t0, std::move(pieces));
}

namespace {

// Whether flown path f may be a piece of this vehicle: flyable, clear by the margin, in the
// field where it must be, and with no pass through the target's capture radius before its end.
bool acceptable_extension(const FlownPath& f, const VehicleSpec& spec, const FlightEnvironment& env) {
  if (!f.flyable || !(f.length > 0.0) || !(f.clearance >= env.clearance_margin)) return false;
  if (!f.inside_field && env.keep_in_field) return false;
  const double capture = capture_radius_of(spec, env);
  return !(capture > 0.0 && remaining_at_first_capture(f.segments, spec.target, capture) > 1e-9 * f.length);
}

// The path p.flown with one waypoint added off the middle of a leg of its polyline, or one
// of its corners pushed outwards, by the distance that makes its flown length (corners laid
// out as every candidate's are) fall in [lo, hi]; found by bisection on that distance, the
// least exposed of the sites that give an acceptable path. Where the straight parts are too
// short for a bulge, this lengthens across corners.
std::shared_ptr<const FlownPath> lengthened_by_waypoint(const FlownPath& base, const VehicleSpec& spec,
                                                        const CostParameters& w, const FlightEnvironment& env,
                                                        double lo, double hi) {
  const std::vector<Vec2>& wps = base.waypoints;
  if (wps.size() < 2 || base.segments.empty() || !(hi >= lo) || !(lo > base.length)) return nullptr;
  const VehicleState state{wps.front(), segment_heading(base.segments.front(), 0.0)};
  // A site: waypoints with index `at` moved (or inserted) at `origin + delta * dir`.
  struct Site {
    size_t at;
    bool insert;
    Vec2 origin, dir;
  };
  std::vector<Site> sites;
  for (size_t j = 0; j + 1 < wps.size(); ++j) {
    const Vec2 d = wps[j + 1] - wps[j];
    if (!(d.norm() > 0.0)) continue;
    const Vec2 n = Vec2(-d.y(), d.x()) / d.norm();
    for (double side : {1.0, -1.0}) sites.push_back({j + 1, true, wps[j] + 0.5 * d, side * n});
  }
  for (size_t j = 1; j + 1 < wps.size(); ++j) {
    const Vec2 a = (wps[j - 1] - wps[j]).normalized(), b = (wps[j + 1] - wps[j]).normalized();
    const Vec2 out = -(a + b);
    if (out.norm() > 1e-9) sites.push_back({j, false, wps[j], out.normalized()});
  }
  const double reach = std::max(env.field.diagonal(), hi);
  std::shared_ptr<const FlownPath> best;
  // A pushed point inside a lethal radius (plus the margin) or outside the field gives no
  // acceptable path in all but rare cases (a corner's arc cutting it off): checked first,
  // with one grid query, since every build is a whole flown path.
  const auto point_ok = [&](const Vec2& q) {
    if (env.keep_in_field && !env.field.contains(q)) return false;
    if (env.exposure_cache) return env.exposure_cache->grid().nearest_to_point(q).value >= env.clearance_margin;
    for (const Threat& t : *env.threats)
      if ((t.position - q).norm() - t.lethal_radius < env.clearance_margin) return false;
    return true;
  };
  for (const Site& site : sites) {
    const auto pushed_ok = [&](double delta) { return point_ok(site.origin + delta * site.dir); };
    const auto build = [&](double delta) {
      std::vector<Vec2> v = wps;
      const Vec2 q = site.origin + delta * site.dir;
      if (site.insert) v.insert(v.begin() + static_cast<std::ptrdiff_t>(site.at), q);
      else v[site.at] = q;
      return flown_path_for(spec, state, std::move(v), w, env);
    };
    // Bracket: a distance whose path is at least lo long, by doubling from the straight-line
    // guess for a tent of the needed extra on a leg.
    double a = 0.0, b = std::max(0.5 * (lo - base.length), 1e-6 * reach);
    std::optional<FlownPath> hit;
    for (int k = 0; k < 40 && b <= reach; ++k, b *= 2.0) {
      if (!pushed_ok(b)) break;
      FlownPath f = build(b);
      if (!f.flyable) break;
      if (f.length >= lo) {
        if (f.length <= hi) hit = std::move(f);
        break;
      }
      a = b;
    }
    if (!hit && b <= reach) {
      for (int k = 0; k < 48; ++k) {
        const double mid = 0.5 * (a + b);
        if (!pushed_ok(mid)) break;
        FlownPath f = build(mid);
        if (!f.flyable) break;
        if (f.length < lo) a = mid;
        else if (f.length > hi) b = mid;
        else {
          hit = std::move(f);
          break;
        }
      }
    }
    if (!hit || !acceptable_extension(*hit, spec, env)) continue;
    if (!best || hit->exposure < best->exposure) best = std::make_shared<const FlownPath>(std::move(*hit));
  }
  return best;
}

}  // namespace

CoordinationFunction with_anchored_detours(const CoordinationFunction& f, const VehicleSpec& spec,
                                           const CostParameters& w, const FlightEnvironment& env,
                                           double theta) {
  const double t0 = f.t0(), tau = theta - t0;
  const FlownPathOptions o = flown_path_options(spec, env);
  std::vector<CoordinationPiece> pieces = f.pieces();
  // Paths that need the least lengthening first; past the first few that get a detour the
  // rest would only add dearer pieces of the same kind.
  std::vector<const CoordinationPiece*> order;
  for (const CoordinationPiece& p : f.pieces())
    if (!p.extension && p.flown && p.tot_max < theta && tau > 0.0) order.push_back(&p);
  std::sort(order.begin(), order.end(), [](const CoordinationPiece* x, const CoordinationPiece* y) {
    return x->tot_max > y->tot_max || (x->tot_max == y->tot_max && x->candidate < y->candidate);
  });
  constexpr int kDetouredPaths = 3;
  int detoured = 0;
  for (const CoordinationPiece* pp : order) {
    if (detoured >= kDetouredPaths) break;
    const CoordinationPiece& p = *pp;
    const double slowest = spec.v_min * tau - p.length, fastest = spec.v_max * tau - p.length;
    if (!(slowest > 0.0) || fastest < slowest) continue;
    // A hair above the slow end, so that rounding in the new length keeps theta inside.
    const double extra = slowest + 1e-9 * (fastest - slowest);
    std::shared_ptr<const FlownPath> longer;
    if (const std::optional<DetouredPath> d = best_detour(*p.flown, extra, *env.threats, env.field, o,
                                                          target_keep_away(spec, env), env.exposure_cache.get()))
      longer = std::make_shared<const FlownPath>(d->path);
    else
      longer = lengthened_by_waypoint(*p.flown, spec, w, env, p.length + extra, p.length + fastest - 1e-9 * (fastest - slowest));
    if (!longer) continue;
    CoordinationPiece x = path_piece(p.candidate, spec, w, t0, longer);
    if (!(x.tot_min <= theta && theta <= x.tot_max)) continue;
    x.extension = true;
    x.detour = longer->length - p.length;
    pieces.push_back(std::move(x));
    ++detoured;
  }
  return CoordinationFunction(f.vehicle(), t0, std::move(pieces));
}

CostParameters cost_parameters(const Scenario& s, const VehicleSpec& v) {
  return {s.weights.w_L, s.weights.w_T, s.weights.w_F, s.weights.v_ref_for(v)};
}

FlownPath flown_path_for(const VehicleSpec& spec, const VehicleState& state,
                         std::vector<Vec2> waypoints, const CostParameters& cost,
                         const FlightEnvironment& env) {
  if (env.threats == nullptr) throw std::invalid_argument("flown_path_for: no threat list");
  FlownPathOptions o = flown_path_options(spec, env);
  o.w_L = cost.w_L;
  o.w_T = cost.w_T;
  if (waypoints.empty()) throw std::invalid_argument("flown_path_for: no waypoints");
  waypoints.front() = state.position;
  return build_flown_path(waypoints, state.heading, *env.threats, flight_field(env.field, state.position, state.heading, o.radius), o,
                          env.exposure_cache.get());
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

CoordinationFunction with_loiter_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                       const CostParameters& w, const FlightEnvironment& env,
                                       double reference_tot, int max_loops) {
  const double t0 = f.t0();
  std::vector<CoordinationPiece> pieces;
  const FlownPathOptions lo = flown_path_options(spec, env);
  for (const CoordinationPiece& p : f.pieces()) {
    if (p.extension) continue;
    pieces.push_back(p);
    if (!p.flown) continue;
    const std::optional<LoiterLoop> loop = best_loiter_loop(*p.flown, *env.threats, env.field, lo, 0.0, target_keep_away(spec, env), env.exposure_cache.get());
    if (!loop) continue;
    int loops = 1;
    if (std::isfinite(reference_tot)) {
      const double need = spec.v_min * (reference_tot - t0) - p.length;
      loops = std::max(1, static_cast<int>(std::ceil(need / loop->length)) + 1);
    }
    loops = std::min(loops, max_loops);
    for (int n = 1; n <= loops; ++n) pieces.push_back(looped_piece(p, spec, w, t0, *loop, n));
  }
  return CoordinationFunction(f.vehicle(), t0, std::move(pieces));
}


// Wire format (little-endian as the host writes it; all vehicles are alike here):
//   int32 vehicle, int32 piece count, float64 t0, then per piece 5 x float64
//   (tot_min, tot_max, a, b, c). An unbounded tot_max is sent as +infinity.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f) {
  std::vector<std::uint8_t> out;
  auto put = [&out](const void* p, size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  const std::int32_t vehicle = f.vehicle();
  const std::int32_t n = static_cast<std::int32_t>(f.pieces().size());
  const double t0 = f.t0();
  put(&vehicle, 4);
  put(&n, 4);
  put(&t0, 8);
  for (const CoordinationPiece& p : f.pieces()) {
    const double v[5] = {p.tot_min, p.tot_max, p.a, p.b, p.c};
    put(v, sizeof v);
  }
  return out;
}

CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 16) throw std::invalid_argument("coordination message too short");
  std::int32_t vehicle = 0, n = 0;
  double t0 = 0.0;
  std::memcpy(&vehicle, bytes.data(), 4);
  std::memcpy(&n, bytes.data() + 4, 4);
  std::memcpy(&t0, bytes.data() + 8, 8);
  if (n < 0 || bytes.size() != 16 + static_cast<size_t>(n) * 40)
    throw std::invalid_argument("coordination message has the wrong length for its piece count");
  std::vector<CoordinationPiece> pieces(static_cast<size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    double v[5];
    std::memcpy(v, bytes.data() + 16 + 40 * static_cast<size_t>(i), sizeof v);
    pieces[i].tot_min = v[0];
    pieces[i].tot_max = v[1];
    pieces[i].a = v[2];
    pieces[i].b = v[3];
    pieces[i].c = v[4];
  }
  return CoordinationFunction(vehicle, t0, std::move(pieces));
}

}  // namespace cti
