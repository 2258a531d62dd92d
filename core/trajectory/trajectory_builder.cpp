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
// Joint fit weights. The length residual is in units of R. The pull towards lambda* only
// chooses among length-matching solutions, and costs a length error ~ w^2 R: a first solve
// with a firm pull finds the region fast, a second from its result with a far weaker pull
// settles the length (started cold, so weak a pull leaves a valley so narrow that the solver
// crawls along it; on random crowded paths 1e-1 then 1e-6 took a median of 21 iterations,
// 1e-3 then 1e-6 took 73). The overrun penalty is strong against the pull but moderate
// against the length: a weight of 1e3 made the problem so stiff that Levenberg-Marquardt took
// 10-30 times more iterations. It aims slightly inside the usable length so the solver's
// residual violation stays inside; a final projection and polish make the fit exact.
constexpr double kPullWeights[] = {1e-1, 1e-6};
constexpr double kOverrunWeight = 10.0;
constexpr double kSegmentMargin = 1e-9;  // relative, inside the usable length

// Corners may use all of a segment but this fraction, so the line left on a tight segment is
// long enough (1e-5 of the segment) for its end points to carry its heading in floating point.
constexpr double kRoomMargin = 1e-5;
double usable_length(double segment_length) { return segment_length * (1.0 - kRoomMargin); }

struct FitGeometry {
  const std::vector<FilletCorner>& corners;
  const std::vector<double>& L;  // segment lengths, corners.size() + 1

  size_t n() const { return corners.size(); }
  // D of the corner at the start / end of segment j (0 at the path's start / target).
  double d_start(size_t j, const double* x) const {
    return j == 0 ? 0.0 : corners[j - 1].tangent_distance(x[j - 1]);
  }
  double d_end(size_t j, const double* x) const {
    return j == n() ? 0.0 : corners[j].tangent_distance(x[j]);
  }
  double overrun(size_t j, const double* x) const { return d_start(j, x) + d_end(j, x) - L[j]; }
  double max_overrun(const double* x) const {
    double worst = -kInf;
    for (size_t j = 0; j <= n(); ++j) worst = std::max(worst, overrun(j, x));
    return worst;
  }
  bool fits(const double* x) const { return max_overrun(x) <= 0.0; }
  double excess(const double* x) const {
    double e = 0.0;
    for (size_t i = 0; i < n(); ++i) e += corners[i].length_excess(x[i]);
    return e;
  }
};

// lambda*, with the corners of every segment that does not fit there moved to their
// smallest-D end: feasible whenever any choice is (the constraints only grow with each D).
std::vector<double> feasible_start(const FitGeometry& geo) {
  std::vector<double> x(geo.n());
  for (size_t i = 0; i < geo.n(); ++i) x[i] = geo.corners[i].lambda_star();
  const std::vector<double> star = x;
  for (size_t j = 0; j <= geo.n(); ++j) {
    if (geo.overrun(j, star.data()) <= 0.0) continue;
    if (j > 0) x[j - 1] = geo.corners[j - 1].min_tangent_distance_lambda();
    if (j < geo.n()) x[j] = geo.corners[j].min_tangent_distance_lambda();
  }
  return x;
}

// Newton steps on the length equation over the corners that can move, keeping every
// segment's fit exact: a step that would overrun a segment stops at the segment's limit and
// the corners that pushed into it are frozen.
void polish_length(const FitGeometry& geo, double target_excess, std::vector<double>& x,
                   double abs_tol) {
  const size_t n = geo.n();
  std::vector<bool> frozen(n, false);
  std::vector<double> step(n), trial(n);
  auto move = [&](double t, std::vector<double>& out) {
    for (size_t i = 0; i < n; ++i)
      out[i] = std::clamp(x[i] + t * step[i], 0.0, geo.corners[i].lambda_w());
  };
  for (int iter = 0; iter < 100; ++iter) {
    const double e = geo.excess(x.data()) - target_excess;
    if (std::abs(e) <= abs_tol) return;
    const double direction = e > 0.0 ? -1.0 : 1.0;  // length excess grows with every lambda
    double g2 = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double lw = geo.corners[i].lambda_w();
      const bool at_bound = direction > 0.0 ? x[i] >= lw : x[i] <= 0.0;
      step[i] = (frozen[i] || at_bound) ? 0.0 : geo.corners[i].length_excess_derivative(x[i]);
      g2 += step[i] * step[i];
    }
    if (g2 <= 0.0) return;
    for (double& s : step) s *= -e / g2;

    move(1.0, trial);
    if (geo.fits(trial.data())) {
      x = trial;
      continue;
    }
    // Largest feasible fraction of the step, by bisection from the feasible t = 0.
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      move(mid, trial);
      (geo.fits(trial.data()) ? lo : hi) = mid;
    }
    move(lo, trial);
    if (geo.fits(trial.data())) x = trial;
    // Freeze the corners that push the blocking segments over.
    move(hi, trial);
    bool froze = false;
    for (size_t j = 0; j <= n; ++j) {
      if (geo.overrun(j, trial.data()) <= 0.0) continue;
      for (size_t i : {j - 1, j}) {
        if (i >= n || frozen[i] || step[i] == 0.0) continue;  // j - 1 wraps for j == 0
        if (geo.corners[i].tangent_distance_derivative(x[i]) * step[i] > 0.0) {
          frozen[i] = true;
          froze = true;
        }
      }
    }
    if (!froze) return;
  }
}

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

StartTurn plan_start_turn(const Vec2& start, double heading, const Vec2& next, double R,
                          int side) {
  if (!start.allFinite() || !next.allFinite() || !std::isfinite(heading))
    throw std::invalid_argument("plan_start_turn: start, heading and next must be finite");
  if (!(R > 0.0) || !std::isfinite(R))
    throw std::invalid_argument(fmt::format("plan_start_turn: R = {} must be positive", R));
  const Vec2 d = next - start;
  const double dist = d.norm();
  if (!(dist > 0.0))
    throw std::invalid_argument("plan_start_turn: next waypoint coincides with the start");

  StartTurn best;
  best.tangent_point = start;
  best.length = dist;
  const Vec2 h(std::cos(heading), std::sin(heading));
  if (std::abs(std::atan2(cross2(h, d), h.dot(d))) <= 1e-12) return best;  // already aimed

  const Vec2 n(-h.y(), h.x());
  double best_length = kInf;
  for (const double sigma : {1.0, -1.0}) {  // left first: it wins ties
    if (side != 0 && sigma != side) continue;
    const Vec2 c = start + sigma * R * n;
    const Vec2 q = next - c;
    const double dq = q.norm();
    if (dq < R) continue;  // next lies inside this turning circle: no tangent line
    const double alpha = std::acos(std::min(1.0, R / dq));
    const double start_angle = std::atan2(-sigma * n.y(), -sigma * n.x());
    const double tangent_angle = std::atan2(q.y(), q.x()) - sigma * alpha;
    double turn = std::fmod(sigma * (tangent_angle - start_angle), 2.0 * M_PI);
    if (turn < 0.0) turn += 2.0 * M_PI;
    const double line = std::sqrt(std::max(0.0, dq * dq - R * R));
    const double length = R * turn + line;
    if (length < best_length) {
      best_length = length;
      best.turns = true;
      best.arc = ArcSegment{c, R, start_angle, sigma * turn};
      best.tangent_point = c + R * Vec2(std::cos(tangent_angle), std::sin(tangent_angle));
      best.length = length;
    }
  }
  if (!best.turns)  // unreachable: the two circles share only the start point
    throw std::runtime_error("plan_start_turn: no tangent line from either turning circle");
  best.extra_length = std::max(0.0, best.length - dist);
  return best;
}

double start_turn_extra_length(const Vec2& start, double heading, const Vec2& next, double R) {
  return plan_start_turn(start, heading, next, R).extra_length;
}

bool FilletOptions::IsValid(std::string* why) const {
  if (!(length_rel_tol > 0.0 && length_rel_tol < 1e-2)) {
    if (why != nullptr)
      *why = fmt::format("length_rel_tol = {} must be in (0, 0.01)", length_rel_tol);
    return false;
  }
  return fit.IsValid(why);
}

CornerFit fit_corner_lambdas(const std::vector<FilletCorner>& corners,
                             const std::vector<double>& segment_lengths, double target_excess,
                             const std::vector<double>& initial_lambda,
                             const LeastSquaresOptions& options) {
  const size_t n = corners.size();
  if (segment_lengths.size() != n + 1)
    throw std::invalid_argument(
        fmt::format("fit_corner_lambdas: {} segment lengths for {} corners (need {})",
                    segment_lengths.size(), n, n + 1));
  if (!initial_lambda.empty() && initial_lambda.size() != n)
    throw std::invalid_argument(fmt::format("fit_corner_lambdas: {} initial lambdas for {} corners",
                                            initial_lambda.size(), n));
  if (!std::isfinite(target_excess))
    throw std::invalid_argument("fit_corner_lambdas: target_excess is not finite");
  double R = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!corners[i].has_transition())
      throw std::invalid_argument(
          fmt::format("fit_corner_lambdas: corner {} (beta = {:.6g} deg) has no transition", i,
                      deg(corners[i].beta())));
    R = std::max(R, corners[i].radius());
  }
  double total = 0.0;
  for (double l : segment_lengths) {
    if (!(l >= 0.0) || !std::isfinite(l))
      throw std::invalid_argument(
          fmt::format("fit_corner_lambdas: segment length {} is invalid", l));
    total += l;
  }

  std::vector<double> usable(n + 1);
  for (size_t j = 0; j <= n; ++j) usable[j] = usable_length(segment_lengths[j]);
  const FitGeometry geo{corners, usable};
  CornerFit result;
  if (n == 0) {
    result.length_error = -target_excess;
    result.max_overrun = -segment_lengths[0];
    result.report.solver = "exact";
    result.report.status = SolverStatus::Converged;
    result.report.message = "no corners";
    return result;
  }

  std::vector<double> star(n), lw(n);
  for (size_t i = 0; i < n; ++i) {
    star[i] = corners[i].lambda_star();
    lw[i] = corners[i].lambda_w();
  }
  const std::vector<double> safe = feasible_start(geo);
  std::vector<double> x = initial_lambda.empty() ? safe : initial_lambda;

  // Residuals over all corners: r[0] length (units of R), r[1..n] pull towards lambda*,
  // r[n+1..2n+1] segment overruns, each a hinge or, once found active, an equality.
  std::vector<double> L_fit(n + 1);
  for (size_t j = 0; j <= n; ++j) L_fit[j] = usable[j] * (1.0 - kSegmentMargin);
  const size_t rows = 1 + n + (n + 1);
  std::vector<char> tight(n + 1, 0);
  double pull = 0.0;
  auto evaluate_all = [&](const double* p, double* r, double* J) {
    if (J != nullptr) std::fill(J, J + rows * n, 0.0);
    double e = -target_excess;
    for (size_t i = 0; i < n; ++i) {
      e += corners[i].length_excess(p[i]);
      if (J != nullptr) J[i] = corners[i].length_excess_derivative(p[i]) / R;
    }
    r[0] = e / R;
    for (size_t i = 0; i < n; ++i) {
      r[1 + i] = pull * (p[i] - star[i]);
      if (J != nullptr) J[(1 + i) * n + i] = pull;
    }
    for (size_t j = 0; j <= n; ++j) {
      const size_t row = 1 + n + j;
      const double over = geo.d_start(j, p) + geo.d_end(j, p) - L_fit[j];
      const bool on = tight[j] || over > 0.0;
      r[row] = on ? kOverrunWeight * over / R : 0.0;
      if (J == nullptr || !on) continue;
      if (j > 0)
        J[row * n + (j - 1)] =
            kOverrunWeight * corners[j - 1].tangent_distance_derivative(p[j - 1]) / R;
      if (j < n) J[row * n + j] = kOverrunWeight * corners[j].tangent_distance_derivative(p[j]) / R;
    }
  };

  // Rounds around the solver: a hinge hides a constraint from the Gauss-Newton model until
  // it is crossed, so a solve creeps along it. Each round turns the hinges that touch into
  // equalities and turns back the ones the solution moved away from (whose multiplier would
  // be negative). Bounds are the solver's business.
  BoundedLeastSquaresProblem problem;
  problem.num_parameters = static_cast<int>(n);
  problem.num_residuals = static_cast<int>(rows);
  problem.lower.assign(n, 0.0);
  problem.upper = lw;
  problem.evaluate = evaluate_all;
  // Segments that do not fit at lambda* will most likely be tight at the solution.
  for (size_t j = 0; j <= n; ++j) tight[j] = geo.overrun(j, star.data()) > 0.0;
  int total_iterations = 0;
  double total_ms = 0.0;
  bool solver_ok = true;
  std::vector<std::vector<char>> seen{tight};
  for (const double stage_pull : kPullWeights) {
    pull = stage_pull;
    for (int round = 0; round < 8 && solver_ok; ++round) {
      std::vector<double> trial = x;
      result.report = solve_least_squares(problem, trial, options);
      total_iterations += result.report.iterations;
      total_ms += result.report.time_ms;
      solver_ok = result.report.status == SolverStatus::Converged ||
                  result.report.status == SolverStatus::MaxIterations;
      if (!solver_ok) break;
      x = trial;
      std::vector<char> next = tight;
      for (size_t j = 0; j <= n; ++j) {
        const double over = geo.d_start(j, x.data()) + geo.d_end(j, x.data()) - L_fit[j];
        // A hinge the solve crept up to becomes an equality; an equality the solution pulls
        // away from (negative multiplier: its residual went negative) becomes a hinge again.
        const bool want =
            tight[j] ? over >= -1e-12 * segment_lengths[j] : over >= -1e-6 * segment_lengths[j];
        next[j] = want;
      }
      // Stop at a fixed point or on a cycle.
      if (next == tight || std::find(seen.begin(), seen.end(), next) != seen.end()) break;
      seen.push_back(next);
      tight = next;
    }
  }
  result.report.iterations = total_iterations;
  result.report.time_ms = total_ms;
  if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) x = safe;

  // Project onto the exact segment constraints: blend towards the feasible start.
  if (!geo.fits(x.data()) && geo.fits(safe.data())) {
    std::vector<double> blend(n);
    for (double t = 1.0 / 1024.0; t <= 1.0; t *= 2.0) {
      for (size_t i = 0; i < n; ++i) blend[i] = x[i] + t * (safe[i] - x[i]);
      if (geo.fits(blend.data())) break;
    }
    x = geo.fits(blend.data()) ? blend : safe;
  }
  if (geo.fits(x.data()))
    polish_length(geo, target_excess, x, 1e-15 * (total + std::abs(target_excess)));

  result.lambda = x;
  result.length_error = geo.excess(x.data()) - target_excess;
  result.max_overrun = FitGeometry{corners, segment_lengths}.max_overrun(x.data());
  return result;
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
        if (before + d > usable_length(lay.seg_len[i]) ||
            d + after > usable_length(lay.seg_len[i + 1]))
          ++rep.crowded_corners;
      }
    }
    // The segment that worst fails to hold its corners' smallest transitions.
    size_t worst = 0;
    double worst_over = 0.0;
    for (size_t j = 0; j <= nc; ++j) {
      const double a = j == 0 ? 0.0 : lay.corners[j - 1].min_tangent_distance();
      const double b = j == nc ? 0.0 : lay.corners[j].min_tangent_distance();
      const double over = a + b - usable_length(lay.seg_len[j]);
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
    if (a + b > usable_length(lay.seg_len[j])) need_fit = true;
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
        if (a + b <= usable_length(lay.seg_len[j])) continue;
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
