#include "core/trajectory/trajectory_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double deg(double rad) { return rad * 180.0 / M_PI; }

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// ---------------------------------------------------------------------------------------
// The polyline being flown: start (after the start turn), corners, target.

struct PathPoint {
  Vec2 p;
  std::string name;  // "waypoint 3", "merged waypoints 3+4"
};

struct Layout {
  std::optional<StartTurn> start_turn;
  double start_arc_length = 0.0;
  std::vector<Vec2> pts;              // pts[0]: where the straight flight starts
  std::vector<FilletCorner> corners;  // at pts[1 .. n-2]
  std::vector<double> seg_len;        // pts.size() - 1
  std::vector<Vec2> seg_dir;          // unit directions of the segments
  double base_length() const {
    double l = start_arc_length;
    for (double s : seg_len) l += s;
    return l;
  }
};

Layout make_layout(const std::vector<PathPoint>& wps, double heading, bool honour, double R) {
  Layout lay;
  Vec2 first_dir = (wps[1].p - wps[0].p).normalized();
  lay.pts.push_back(wps[0].p);
  if (honour) {
    StartTurn st = plan_start_turn(wps[0].p, heading, wps[1].p, R);
    if (st.turns) {
      lay.start_arc_length = st.arc.radius * std::abs(st.arc.sweep);
      lay.pts[0] = st.tangent_point;
      // The line leaves the arc along its final heading (also when it has zero length).
      first_dir = Vec2(std::cos(segment_heading(st.arc, lay.start_arc_length)),
                       std::sin(segment_heading(st.arc, lay.start_arc_length)));
    } else {
      first_dir = Vec2(std::cos(heading), std::sin(heading));
    }
    lay.start_turn = st;
  }
  for (size_t i = 1; i < wps.size(); ++i) lay.pts.push_back(wps[i].p);
  for (size_t i = 0; i + 1 < lay.pts.size(); ++i) {
    lay.seg_len.push_back((lay.pts[i + 1] - lay.pts[i]).norm());
    lay.seg_dir.push_back(i == 0 ? first_dir : (lay.pts[i + 1] - lay.pts[i]).normalized());
  }
  for (size_t i = 1; i + 1 < lay.pts.size(); ++i)
    lay.corners.emplace_back(lay.pts[i], lay.seg_dir[i - 1], lay.seg_dir[i], R);
  return lay;
}

// Segments of the trajectory for a layout and its corner parameters. Each line starts where
// the previous arc ends and runs along its polyline segment's direction for exactly the room
// the corners leave, so the joins are exact up to rounding; lines with no room are left out.
std::vector<PathSegment> assemble(const Layout& lay, const std::vector<double>& lambda) {
  std::vector<PathSegment> segs;
  double scale = 1.0;
  for (const Vec2& p : lay.pts) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double min_line = 1e-12 * scale;
  auto add_arc = [&segs](const ArcSegment& a) {
    if (a.radius * std::abs(a.sweep) > 0.0) segs.emplace_back(a);
  };
  Vec2 cursor = lay.pts.front();
  if (lay.start_turn && lay.start_turn->turns) {
    add_arc(lay.start_turn->arc);
    cursor = segment_end(lay.start_turn->arc);
  }
  const size_t nc = lay.corners.size();
  for (size_t j = 0; j <= nc; ++j) {
    const double d_start = j == 0 ? 0.0 : lay.corners[j - 1].tangent_distance(lambda[j - 1]);
    const double d_end = j == nc ? 0.0 : lay.corners[j].tangent_distance(lambda[j]);
    const double room = lay.seg_len[j] - d_start - d_end;
    if (room > min_line) {
      const Vec2 to = cursor + room * lay.seg_dir[j];
      segs.emplace_back(LineSegment{cursor, to});
      cursor = to;
    }
    if (j == nc) break;
    for (const ArcSegment& a : lay.corners[j].arcs(lambda[j])) add_arc(a);
    cursor = segment_end(segs.back());
  }
  return segs;
}

std::string corner_name(const std::vector<PathPoint>& wps, size_t corner) {
  return wps[corner + 1].name;
}

}  // namespace

// -----------------------------------------------------------------------------------------

bool FilletOptions::IsValid(std::string* why) const {
  if (!(length_rel_tol > 0.0 && length_rel_tol < 1e-2)) {
    if (why != nullptr)
      *why = fmt::format("length_rel_tol = {} must be in (0, 0.01)", length_rel_tol);
    return false;
  }
  return fit.IsValid(why);
}

TrajectoryBuild build_length_matched_trajectory(const std::vector<Vec2>& waypoints,
                                                double start_heading, double speed,
                                                double psi_dot_max, double t0,
                                                const FilletOptions& options) {
  std::string why;
  if (!options.IsValid(&why))
    throw std::invalid_argument("build_length_matched_trajectory: " + why);
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw std::invalid_argument(
        fmt::format("build_length_matched_trajectory: speed = {} must be positive", speed));
  if (!(psi_dot_max > 0.0) || !std::isfinite(psi_dot_max))
    throw std::invalid_argument(fmt::format(
        "build_length_matched_trajectory: psi_dot_max = {} must be positive", psi_dot_max));
  if (!std::isfinite(start_heading) || !std::isfinite(t0))
    throw std::invalid_argument(
        "build_length_matched_trajectory: start_heading and t0 must be finite");
  if (waypoints.size() < 2)
    throw std::invalid_argument(fmt::format(
        "build_length_matched_trajectory: {} waypoints, need at least 2", waypoints.size()));
  double scale = 1.0;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].allFinite())
      throw std::invalid_argument(
          fmt::format("build_length_matched_trajectory: waypoint {} is not finite", i));
    scale = std::max(scale, waypoints[i].cwiseAbs().maxCoeff());
  }
  const double R = speed / psi_dot_max;

  std::vector<PathPoint> wps;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const bool last = i + 1 == waypoints.size();
    if (!wps.empty() && (waypoints[i] - wps.back().p).norm() <= 1e-12 * scale) {
      if (last && wps.size() > 1) wps.back() = {waypoints[i], fmt::format("waypoint {}", i)};
      continue;
    }
    wps.push_back({waypoints[i], fmt::format("waypoint {}", i)});
  }
  if (wps.size() < 2)
    throw std::invalid_argument("build_length_matched_trajectory: the waypoints span no distance");

  TrajectoryBuild out;
  TrajectoryBuildReport& rep = out.report;
  rep.polyline_length = polyline_length(waypoints);
  rep.start_turn_extra = options.honour_start_heading
                             ? start_turn_extra_length(wps[0].p, start_heading, wps[1].p, R)
                             : 0.0;
  rep.target_length = rep.polyline_length + rep.start_turn_extra;

  // Drop straight passes and give way where no transition fits, until every segment can
  // hold its corners' smallest transitions.
  std::vector<std::string> notes;
  Layout lay;
  bool first_layout = true;
  for (;;) {
    lay = make_layout(wps, start_heading, options.honour_start_heading, R);
    const size_t nc = lay.corners.size();
    std::vector<size_t> straight;
    for (size_t i = 0; i < nc; ++i)
      if (lay.corners[i].is_straight()) straight.push_back(i);
    if (!straight.empty()) {
      for (auto it = straight.rbegin(); it != straight.rend(); ++it)
        wps.erase(wps.begin() + static_cast<long>(*it + 1));
      continue;
    }
    if (first_layout) {
      first_layout = false;
      std::vector<double> star(nc);
      for (size_t i = 0; i < nc; ++i)
        star[i] = lay.corners[i].has_transition() ? lay.corners[i].lambda_star() : 0.0;
      for (size_t i = 0; i < nc; ++i) {
        const double d = lay.corners[i].tangent_distance(star[i]);
        const double before = i == 0 ? 0.0 : lay.corners[i - 1].tangent_distance(star[i - 1]);
        const double after = i + 1 == nc ? 0.0 : lay.corners[i + 1].tangent_distance(star[i + 1]);
        if (before + d > usable_leg_length(lay.seg_len[i]) ||
            d + after > usable_leg_length(lay.seg_len[i + 1]))
          ++rep.crowded_corners;
      }
    }
    // The segment that worst fails to hold its corners' smallest transitions.
    size_t worst = 0;
    double worst_over = 0.0;
    for (size_t j = 0; j <= nc; ++j) {
      const double a = j == 0 ? 0.0 : lay.corners[j - 1].min_tangent_distance();
      const double b = j == nc ? 0.0 : lay.corners[j].min_tangent_distance();
      const double over = a + b - usable_leg_length(lay.seg_len[j]);
      if (over > worst_over) {
        worst_over = over;
        worst = j;
      }
    }
    if (worst_over <= 0.0) break;

    const size_t j = worst;
    const bool has_a = j > 0, has_b = j < nc;
    const size_t a = j - 1, b = j;  // corner indices (valid when has_a / has_b)
    auto corner_text = [&](size_t c) {
      const FilletCorner& k = lay.corners[c];
      if (k.is_reversal())
        return fmt::format("corner at {} (beta = {:.4g} deg) reverses the path",
                           corner_name(wps, c), deg(k.beta()));
      return fmt::format("corner at {} (beta = {:.4g} deg) needs D >= {:.4g} m",
                         corner_name(wps, c), deg(k.beta()), k.min_tangent_distance());
    };
    std::string what;
    if (has_a && has_b)
      what = fmt::format("{} and {} but the segment between them is {:.4g} m", corner_text(a),
                         corner_text(b), lay.seg_len[j]);
    else if (has_b)
      what = fmt::format("{} but only {:.4g} m remain after the start", corner_text(b),
                         lay.seg_len[j]);
    else
      what = fmt::format("{} but only {:.4g} m remain before the target", corner_text(a),
                         lay.seg_len[j]);

    auto drop = [&](size_t corner) {
      notes.push_back(fmt::format("{}: dropped {}", what, wps[corner + 1].name));
      wps.erase(wps.begin() + static_cast<long>(corner + 1));
      ++rep.removed_waypoints;
    };
    if (has_a && lay.corners[a].is_reversal())
      drop(a);
    else if (has_b && lay.corners[b].is_reversal())
      drop(b);
    else if (!has_a)
      drop(b);
    else if (!has_b)
      drop(a);
    else {
      // A short interior segment becomes one corner: where the neighbouring segments' lines
      // meet when both corners turn the same way and not too far in total, else its middle.
      const FilletCorner& ca = lay.corners[a];
      const FilletCorner& cb = lay.corners[b];
      Vec2 merged = 0.5 * (lay.pts[a + 1] + lay.pts[b + 1]);
      if (ca.turn_sign() == cb.turn_sign() && ca.beta() + cb.beta() < 0.9 * M_PI) {
        const Vec2 u = ca.dir_in(), w = cb.dir_out();
        const double den = cross2(u, w);
        if (std::abs(den) > 1e-12) {
          // pts[a+1] + t u = pts[b+1] - s w
          const Vec2 r = lay.pts[b + 1] - lay.pts[a + 1];
          const double t = cross2(r, w) / den;
          const double s = -cross2(r, u) / den;
          if (t > 0.0 && s > 0.0) merged = lay.pts[a + 1] + t * u;
        }
      }
      const std::string name = fmt::format("merged {}+{}", wps[a + 1].name, wps[b + 1].name);
      notes.push_back(fmt::format("{}: {} and {} merged into one corner at ({:.4g}, {:.4g})", what,
                                  wps[a + 1].name, wps[b + 1].name, merged.x(), merged.y()));
      wps[a + 1] = {merged, name};
      wps.erase(wps.begin() + static_cast<long>(b + 1));
      rep.removed_waypoints += 1;
    }
    // A merged or newly adjacent point may coincide with its neighbour: drop the interior
    // one (start and target stay).
    for (size_t k = 1; k < wps.size();) {
      if ((wps[k].p - wps[k - 1].p).norm() > 1e-12 * scale) {
        ++k;
      } else if (k + 1 < wps.size()) {
        wps.erase(wps.begin() + static_cast<long>(k));
      } else if (k > 1) {
        wps.erase(wps.begin() + static_cast<long>(k - 1));
        --k;
      } else {
        throw std::runtime_error(
            "build_length_matched_trajectory: the path returns to its start and "
            "no corner of it fits: " +
            notes.back());
      }
    }
  }

  // Corner parameters: lambda* where everything fits, else the joint fit.
  const size_t nc = lay.corners.size();
  const double target_excess = rep.target_length - lay.base_length();
  const double abs_tol = options.length_rel_tol * rep.target_length;
  std::vector<double> lambda(nc);
  for (size_t i = 0; i < nc; ++i) lambda[i] = lay.corners[i].lambda_star();
  bool need_fit = options.force_joint_fit || std::abs(target_excess) > 0.1 * abs_tol;
  for (size_t j = 0; j <= nc && !need_fit; ++j) {
    const double a = j == 0 ? 0.0 : lay.corners[j - 1].tangent_distance(lambda[j - 1]);
    const double b = j == nc ? 0.0 : lay.corners[j].tangent_distance(lambda[j]);
    if (a + b > usable_leg_length(lay.seg_len[j])) need_fit = true;
  }
  if (need_fit && nc > 0) {
    const CornerFit fit =
        fit_corner_lambdas(lay.corners, lay.seg_len, target_excess, {}, options.fit);
    rep.used_joint_fit = true;
    rep.fit = fit.report;
    lambda = fit.lambda;
  }

  out.trajectory = Trajectory(assemble(lay, lambda), speed, t0);
  rep.trajectory_length = out.trajectory.length();
  rep.flown_polyline = lay.pts;
  rep.corner_lambda = lambda;
  rep.length_matched = std::abs(rep.trajectory_length - rep.target_length) <= abs_tol;

  if (!rep.length_matched) {
    double lo = lay.base_length(), hi = lay.base_length();
    for (size_t i = 0; i < nc; ++i) {
      lo += lay.corners[i].length_excess(0.0);
      hi += lay.corners[i].length_excess(lay.corners[i].lambda_w());
    }
    std::string reason;
    if (nc == 0) {
      reason = "no corner is left to take up the length";
    } else if (rep.target_length > hi || rep.target_length < lo) {
      reason = fmt::format("the corners span {:.6g} .. {:.6g} m even with unlimited room", lo, hi);
    } else {
      // Name the segments too short for their corners at lambda*.
      std::vector<std::string> short_segments;
      for (size_t j = 0; j <= nc; ++j) {
        const double a =
            j == 0 ? 0.0 : lay.corners[j - 1].tangent_distance(lay.corners[j - 1].lambda_star());
        const double b =
            j == nc ? 0.0 : lay.corners[j].tangent_distance(lay.corners[j].lambda_star());
        if (a + b <= usable_leg_length(lay.seg_len[j])) continue;
        auto text = [&](size_t c, double d) {
          return fmt::format("{} (beta = {:.4g} deg) needs D = {:.4g} m", corner_name(wps, c),
                             deg(lay.corners[c].beta()), d);
        };
        std::string who = j == 0
                              ? text(j, b)
                              : (j == nc ? text(j - 1, a) : text(j - 1, a) + " and " + text(j, b));
        short_segments.push_back(
            fmt::format("{} at lambda* but the segment gives {:.4g} m", who, lay.seg_len[j]));
      }
      reason = "the corners' room is too short: ";
      for (size_t k = 0; k < short_segments.size(); ++k)
        reason += (k == 0 ? "" : ", ") + short_segments[k];
      reason += " (fit: " + rep.fit.BriefReport() + ")";
    }
    notes.push_back(
        fmt::format("length not matched: {}; achievable length {:.6g} m vs polyline {:.6g} m "
                    "(+ start turn {:.6g} m = {:.6g} m)",
                    reason, rep.trajectory_length, rep.polyline_length, rep.start_turn_extra,
                    rep.target_length));
  } else if (!notes.empty()) {
    notes.push_back("length matched by the remaining corners");
  }
  for (size_t i = 0; i < notes.size(); ++i) rep.message += (i == 0 ? "" : "; ") + notes[i];
  return out;
}

}  // namespace cti
