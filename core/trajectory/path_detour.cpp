#include "core/trajectory/path_detour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "core/trajectory/segment_exposure_cache.hpp"

namespace cti {

double PathDetour::chord() const { return 4.0 * radius * std::sin(angle) + 2.0 * leg * std::cos(angle); }

double PathDetour::extra_length() const { return 4.0 * radius * angle + 2.0 * leg - chord(); }

double PathDetour::offset() const { return 2.0 * radius * (1.0 - std::cos(angle)) + leg * std::sin(angle); }

double detour_leg_for(double extra, double radius, double angle) {
  return (extra - 4.0 * radius * (angle - std::sin(angle))) / (2.0 * (1.0 - std::cos(angle)));
}

double detour_angle_without_legs(double extra, double radius) {
  // 4 r (a - sin a) rises from 0 to 4 r (pi/2 - 1) on (0, pi/2]: bisection to rounding.
  if (!(extra > 0.0) || !(radius > 0.0) || extra > 4.0 * radius * (M_PI / 2.0 - 1.0))
    return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = M_PI / 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double a = 0.5 * (lo + hi);
    (4.0 * radius * (a - std::sin(a)) < extra ? lo : hi) = a;
  }
  return hi;
}

std::vector<PathSegment> detour_segments(const LineSegment& line, const PathDetour& d) {
  const Vec2 dir = line.p1 - line.p0;
  const double len = dir.norm();
  if (!(len > 0.0)) throw std::invalid_argument("detour_segments: the line has no length");
  Vec2 pos = line.p0 + d.from * (dir / len);
  double heading = std::atan2(dir.y(), dir.x());
  std::vector<PathSegment> out;
  const auto arc = [&](double turn) {
    const Vec2 left(-std::sin(heading), std::cos(heading));
    const Vec2 centre = pos + (turn > 0.0 ? 1.0 : -1.0) * d.radius * left;
    const Vec2 r0 = pos - centre;
    const double start = std::atan2(r0.y(), r0.x());
    out.emplace_back(ArcSegment{centre, d.radius, start, turn});
    pos = centre + d.radius * Vec2(std::cos(start + turn), std::sin(start + turn));
    heading += turn;
  };
  const auto leg = [&] {
    if (!(d.leg > 0.0)) return;
    const Vec2 next = pos + d.leg * Vec2(std::cos(heading), std::sin(heading));
    out.emplace_back(LineSegment{pos, next});
    pos = next;
  };
  arc(d.side * d.angle);
  leg();
  arc(-2.0 * d.side * d.angle);
  leg();
  arc(d.side * d.angle);
  return out;
}

std::optional<DetouredPath> best_detour(const FlownPath& path, double extra, const std::vector<Threat>& threats,
                                        const Rect& field, const FlownPathOptions& options,
                                        const KeepAway& keep_away, SegmentExposureCache* given_cache) {
  if (!path.flyable || !(extra > 0.0) || !std::isfinite(extra) || !(options.radius > 0.0)) return std::nullopt;
  std::optional<SegmentExposureCache> own;
  if (given_cache != nullptr &&
      !given_cache->serves(threats, options.distance_floor, options.arc_rel_tol, options.tail_tol))
    throw std::invalid_argument("best_detour: the exposure cache is for another threat list, floor or tolerance");
  SegmentExposureCache& cache = given_cache != nullptr
                                    ? *given_cache
                                    : own.emplace(threats, options.distance_floor, options.arc_rel_tol, options.tail_tol);
  const ThreatGrid& grid = cache.grid();
  const double r = options.radius;
  double scale = 1.0;
  for (const Vec2& p : path.waypoints) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double field_tol = 1e-9 * scale;

  // The shapes adding `extra`: the one without legs where it exists, and legs for first turns
  // from pi/12 to pi/2 (shallower shapes reach less far off the line over a longer chord).
  std::vector<std::pair<double, double>> shapes;  // (angle, leg)
  if (const double a = detour_angle_without_legs(extra, r); std::isfinite(a)) shapes.push_back({a, 0.0});
  for (double a : {M_PI / 2.0, 5.0 * M_PI / 12.0, M_PI / 3.0, M_PI / 4.0, M_PI / 6.0, M_PI / 9.0, M_PI / 12.0}) {
    const double h = detour_leg_for(extra, r, a);
    if (h > 0.0) shapes.push_back({a, h});
  }

  std::optional<DetouredPath> best;
  for (size_t k = 0; k < path.segments.size(); ++k) {
    const auto* line = std::get_if<LineSegment>(&path.segments[k]);
    if (line == nullptr) continue;
    const double len = (line->p1 - line->p0).norm();
    if (!(len > 0.0)) continue;
    for (const auto& [angle, leg] : shapes) {
      PathDetour d;
      d.segment = static_cast<int>(k);
      d.radius = r;
      d.angle = angle;
      d.leg = leg;
      const double room = len - d.chord();
      if (!(room >= 0.0)) continue;
      constexpr int kPositions = 9;
      for (int j = 0; j < kPositions; ++j) {
        d.from = room * (kPositions == 1 ? 0.5 : static_cast<double>(j) / (kPositions - 1));
        for (double side : {1.0, -1.0}) {
          d.side = side;
          const std::vector<PathSegment> bulge = detour_segments(*line, d);
          // Exact queries, cheapest first: the field, the keep-away circle, the lethal radii.
          bool ok = true;
          double clearance = std::numeric_limits<double>::infinity();
          for (const PathSegment& s : bulge) {
            if (!segment_inside(field, s, field_tol) ||
                (keep_away.radius > 0.0 && distance_to_segment(keep_away.centre, s) < keep_away.radius)) {
              ok = false;
              break;
            }
            const ThreatGrid::Nearest n = nearest_threat(grid, s);
            if (n.index >= 0) clearance = std::min(clearance, n.value);
            if (clearance < options.clearance_margin) {
              ok = false;
              break;
            }
          }
          if (!ok) continue;
          DetouredPath out;
          out.detour = d;
          FlownPath& f = out.path;
          f = path;
          f.segments.clear();
          for (size_t i = 0; i < path.segments.size(); ++i) {
            if (i != k) {
              f.segments.push_back(path.segments[i]);
              continue;
            }
            const Vec2 leave = segment_start(bulge.front()), rejoin = segment_end(bulge.back());
            if (d.from > 0.0) f.segments.emplace_back(LineSegment{line->p0, leave});
            f.segments.insert(f.segments.end(), bulge.begin(), bulge.end());
            if ((line->p1 - rejoin).norm() > 0.0 && room - d.from > 0.0) f.segments.emplace_back(LineSegment{rejoin, line->p1});
          }
          f.length = 0.0;
          f.exposure = 0.0;
          for (const PathSegment& s : f.segments) {
            f.length += segment_length(s);
            f.exposure += cache.segment(s);
          }
          if (best && f.exposure >= best->path.exposure) continue;
          best = std::move(out);
        }
      }
    }
  }
  if (best) {
    // The clearance of the whole new path, exactly (the part of the line it leaves out may
    // have been the nearest).
    FlownPath& f = best->path;
    f.clearance = std::numeric_limits<double>::infinity();
    f.nearest_threat.clear();
    for (const PathSegment& s : f.segments) {
      const ThreatGrid::Nearest n = nearest_threat(grid, s);
      if (n.index >= 0 && n.value < f.clearance) f.clearance = n.value, f.nearest_threat = threats[n.index].id;
    }
  }
  return best;
}

}  // namespace cti
