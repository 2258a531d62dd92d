#include "core/coordination/extension_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "core/trajectory/flight_environment.hpp"
#include "core/trajectory/path_detour.hpp"

namespace cti {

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
  const FlownPathOptions lo = flown_path_options(spec, w, env);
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
  const FlownPathOptions o = flown_path_options(spec, w, env);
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

CoordinationFunction with_loiter_loops(const CoordinationFunction& f, const VehicleSpec& spec,
                                       const CostParameters& w, const FlightEnvironment& env,
                                       double reference_tot, int max_loops) {
  const double t0 = f.t0();
  std::vector<CoordinationPiece> pieces;
  const FlownPathOptions lo = flown_path_options(spec, w, env);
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

}  // namespace cti
