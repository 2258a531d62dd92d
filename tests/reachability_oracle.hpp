#pragma once
// The tests' own answer to "does a curvature-bounded path from this start pose to this target
// exist that stays clear of every lethal radius?", written apart from the planner's search
// (core/trajectory) and threat code (core/threats) so that it checks a refusal rather than
// repeats it. It uses only Eigen and the plain model types.
//
// Method: a roadmap over lattice states (x_i, y_j, psi_k) whose links are exact Dubins shortest
// paths (closed form, all six words) at the vehicle's smallest turn radius R, searched by A*
// (Dijkstra with the straight-line distance to the target as heuristic). The start pose is
// linked to the lattice by Dubins paths too, and every state (and the start) tries the goal
// link "turn at R toward the target, then straight". Every link is checked by samples at
// spacing h against each disc at lethal_radius + clearance_margin + h/2 (no point between two
// samples is more than h/2 from one of them) and against the field shrunk by h/2, so a path it
// returns is valid; a path it misses (between lattice states, or needing a finer one) only
// weakens the tests that use it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"

namespace cti::testing_support {

struct OracleOptions {
  double radius = 0.0;            // the vehicle's smallest turn radius R: every turn has radius >= R
  double clearance_margin = 0.0;  // stay this far outside every lethal radius
  double capture_radius = 0.0;    // the path may not pass within this of the target before its end
  bool keep_in_field = true;      // the whole path inside `field`
  // Position lattice spacing; 0: automatic, min(R, diagonal / 60), raised where needed so that a
  // turn by one heading step spans at most 17 cells and the lattice holds at most 150000 states.
  double cell = 0.0;
  int headings = 8;  // heading samples (>= 4)
  // The path must fly one full circle of radius R at some lattice state (a loiter loop, clear
  // like the rest): a vehicle on it can then add 2 pi R of length per extra loop.
  bool through_loop = false;
};

struct OracleResult {
  bool found = false;
  // The found path, densely sampled (spacing <= R/100 and <= cell/10), start first, target last.
  std::vector<Vec2> samples;
  double length = 0.0;     // exact arc length of the found path (its loop included)
  std::string resolution;  // lattice, headings, links and check spacing of this query
  double cell = 0.0;       // the lattice spacing used
  long expanded = 0;       // lattice states expanded by the search

  std::string describe() const {
    char head[160];
    if (found)
      std::snprintf(head, sizeof head, "found: %.3f m, %zu samples, %ld states expanded", length, samples.size(),
                    expanded);
    else
      std::snprintf(head, sizeof head, "not found (%ld states expanded)", expanded);
    return std::string(head) + "; " + resolution;
  }
};

namespace reach_detail {

constexpr double kTwoPi = 2.0 * M_PI;

// [0, 2 pi); a value within rounding of 2 pi becomes 0 so that no word gains a spurious loop.
inline double mod2pi(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  if (a > kTwoPi - 1e-10) a = 0.0;
  return a;
}
inline double angle_diff(double a, double b) {  // a - b in (-pi, pi]
  double d = std::fmod(a - b, kTwoPi);
  if (d > M_PI) d -= kTwoPi;
  if (d <= -M_PI) d += kTwoPi;
  return d;
}

struct Pose {
  Vec2 p = Vec2::Zero();
  double psi = 0.0;
};

// One piece of a link: turn = +1 left (counter-clockwise) at R, -1 right at R, 0 straight.
struct Piece {
  int turn = 0;
  double length = 0.0;
};

struct Link {
  Pose from;
  std::array<Piece, 3> pieces{};
  int count = 0;
  double length = 0.0;
  const char* word = "";
};

// The pose `s` metres along a piece that starts at `a`.
inline Pose along(const Pose& a, int turn, double s, double R) {
  if (turn == 0) return {a.p + s * Vec2(std::cos(a.psi), std::sin(a.psi)), a.psi};
  const double sg = turn;
  const Vec2 centre = a.p + sg * R * Vec2(-std::sin(a.psi), std::cos(a.psi));
  const double psi = a.psi + sg * s / R;
  return {centre + sg * R * Vec2(std::sin(psi), -std::cos(psi)), psi};
}

inline Pose link_end(const Link& l, double R) {
  Pose q = l.from;
  for (int i = 0; i < l.count; ++i) q = along(q, l.pieces[i].turn, l.pieces[i].length, R);
  return q;
}

// Points along `l` at arc-length spacing <= `spacing` (each piece cut into equal parts), its
// end last; its start first only with include_first. Pieces shorter than a nanometre are skipped.
inline void sample_link(const Link& l, double R, double spacing, std::vector<Vec2>& out, bool include_first) {
  if (include_first) out.push_back(l.from.p);
  Pose q = l.from;
  for (int i = 0; i < l.count; ++i) {
    const Piece& pc = l.pieces[i];
    if (pc.length < 1e-9) continue;
    const long n = std::max(1L, static_cast<long>(std::ceil(pc.length / spacing - 1e-9)));
    for (long k = 1; k <= n; ++k) out.push_back(along(q, pc.turn, pc.length * k / n, R).p);
    q = along(q, pc.turn, pc.length, R);
  }
}

// Calls ok(p) at points along one piece from pose a at spacing <= `spacing`, its end last and
// its start left out, until ok says false; returns whether all were ok. Steps along an arc
// by rotation, re-anchored on the exact closed form every 16 steps.
template <class Ok>
bool for_each_sample(const Pose& a, const Piece& pc, double R, double spacing, Ok&& ok) {
  if (pc.length < 1e-9) return true;
  const long n = std::max(1L, static_cast<long>(std::ceil(pc.length / spacing - 1e-9)));
  const double ds = pc.length / n;
  if (pc.turn == 0) {
    const Vec2 u(std::cos(a.psi), std::sin(a.psi));
    for (long k = 1; k <= n; ++k)
      if (!ok(Vec2(a.p + (ds * k) * u))) return false;
    return true;
  }
  const double sg = pc.turn;
  const Vec2 centre = a.p + sg * R * Vec2(-std::sin(a.psi), std::cos(a.psi));
  const double dphi = sg * ds / R, cd = std::cos(dphi), sd = std::sin(dphi);
  Vec2 rel = a.p - centre;
  for (long k = 1; k <= n; ++k) {
    if (k % 16 == 0 || k == n)
      rel = along(a, pc.turn, ds * k, R).p - centre;
    else
      rel = Vec2(cd * rel.x() - sd * rel.y(), sd * rel.x() + cd * rel.y());
    if (!ok(Vec2(centre + rel))) return false;
  }
  return true;
}

// The six Dubins words, their turns, and the normalised closed form (LaValle, Planning
// Algorithms 15.3.1; Shkel & Lumelsky 2001): alpha, beta are the headings relative to the
// start-to-end direction, d the distance over R. Returns false when the word does not exist.
enum Word { LSL, RSR, LSR, RSL, RLR, LRL };
constexpr int kWordTurns[6][3] = {{1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1}, {-1, 1, -1}, {1, -1, 1}};
constexpr const char* kWordNames[6] = {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"};

inline bool dubins_word_params(int word, double alpha, double beta, double d, double out[3]) {
  const double sa = std::sin(alpha), sb = std::sin(beta), ca = std::cos(alpha), cb = std::cos(beta);
  const double cab = std::cos(alpha - beta);
  switch (word) {
    case LSL: {
      const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
      if (p2 < 0.0) return false;
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      out[0] = mod2pi(tmp - alpha), out[1] = std::sqrt(p2), out[2] = mod2pi(beta - tmp);
      return true;
    }
    case RSR: {
      const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
      if (p2 < 0.0) return false;
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      out[0] = mod2pi(alpha - tmp), out[1] = std::sqrt(p2), out[2] = mod2pi(tmp - beta);
      return true;
    }
    case LSR: {
      const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
      if (p2 < 0.0) return false;
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      out[0] = mod2pi(tmp - alpha), out[1] = p, out[2] = mod2pi(tmp - beta);
      return true;
    }
    case RSL: {
      const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
      if (p2 < 0.0) return false;
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      out[0] = mod2pi(alpha - tmp), out[1] = p, out[2] = mod2pi(beta - tmp);
      return true;
    }
    case RLR: {
      const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
      if (std::abs(c) > 1.0) return false;
      const double p = mod2pi(kTwoPi - std::acos(c));
      const double t = mod2pi(alpha - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
      out[0] = t, out[1] = p, out[2] = mod2pi(alpha - beta - t + p);
      return true;
    }
    case LRL: {
      const double c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
      if (std::abs(c) > 1.0) return false;
      const double p = mod2pi(kTwoPi - std::acos(c));
      const double t = mod2pi(-alpha - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
      out[0] = t, out[1] = p, out[2] = mod2pi(beta - alpha - t + p);
      return true;
    }
  }
  return false;
}

// The Dubins path of one word from a to b at radius R, as the closed form gives it (not checked).
inline std::optional<Link> dubins_word(const Pose& a, const Pose& b, double R, int word) {
  const Vec2 delta = b.p - a.p;
  const double theta = std::atan2(delta.y(), delta.x());
  const double d = delta.norm() / R;
  double par[3];
  if (!dubins_word_params(word, mod2pi(a.psi - theta), mod2pi(b.psi - theta), d, par)) return std::nullopt;
  Link l;
  l.from = a, l.count = 3, l.word = kWordNames[word];
  for (int i = 0; i < 3; ++i) l.pieces[i] = {kWordTurns[word][i], par[i] * R}, l.length += par[i] * R;
  return l;
}

// True when `l` ends at pose b (the closed form is trusted only after this check).
inline bool ends_at(const Link& l, const Pose& b, double R) {
  const Pose e = link_end(l, R);
  const double tol = 1e-8 * (R + l.length + (b.p - l.from.p).norm());
  return (e.p - b.p).norm() <= tol && std::abs(angle_diff(e.psi, b.psi)) <= 1e-8;
}

// The shortest Dubins path from a to b at radius R among the words that truly end at b.
inline std::optional<Link> dubins_shortest(const Pose& a, const Pose& b, double R) {
  std::optional<Link> best;
  for (int w = 0; w < 6; ++w) {
    auto l = dubins_word(a, b, R, w);
    if (l && (!best || l->length < best->length) && ends_at(*l, b, R)) best = l;
  }
  return best;
}

// The goal link: a turn at R (turn = +1 left, -1 right) from a until heading at the target,
// then straight to it. None when the target lies inside (or on) that turning circle.
inline std::optional<Link> turn_then_straight(const Pose& a, const Vec2& target, double R, int turn) {
  const double sg = turn;
  const Vec2 centre = a.p + sg * R * Vec2(-std::sin(a.psi), std::cos(a.psi));
  const Vec2 to_target = target - centre;
  const double D = to_target.norm();
  if (!(D > R * (1.0 + 1e-9))) return std::nullopt;
  const double phi = std::atan2(to_target.y(), to_target.x());
  const double gamma = std::acos(R / D);
  const double tangent_angle = phi - sg * gamma;  // where the line leaves the circle, seen from its centre
  const double start_angle = a.psi - sg * M_PI / 2.0;
  const double sweep = mod2pi(sg * (tangent_angle - start_angle));
  Link l;
  l.from = a, l.count = 2, l.word = turn > 0 ? "LS" : "RS";
  l.pieces[0] = {turn, sweep * R};
  l.pieces[1] = {0, std::sqrt(D * D - R * R)};
  l.length = l.pieces[0].length + l.pieces[1].length;
  const Vec2 end = link_end(l, R).p;
  if ((end - target).norm() > 1e-8 * (R + l.length)) return std::nullopt;
  return l;
}

// Where a sample may lie: outside every disc grown by margin + h/2, inside the field shrunk by
// h/2 (with keep_in_field), and, off the final straight leg, outside the capture disc grown by
// h/2. A bitmap of cells that are wholly free, wholly blocked or mixed answers most samples;
// mixed cells and points off the bitmap are checked exactly.
class FreeSpace {
 public:
  FreeSpace(const std::vector<Threat>& threats, const Rect& field, const Vec2& target, const OracleOptions& o,
            double h, const Rect& region, double g)
      : threats_(threats), target_(target), keep_in_field_(o.keep_in_field), g_(g), region_(region) {
    const double eps = 1e-9 * (1.0 + field.diagonal());
    inner_ = {field.x_min + h / 2, field.y_min + h / 2, field.x_max - h / 2, field.y_max - h / 2};
    for (const Threat& t : threats) {
      const double need = t.lethal_radius + o.clearance_margin + h / 2 + eps;
      need2_.push_back(need * need);
    }
    capture_need_ = o.capture_radius + h / 2 + eps;
    nx_ = std::max(1L, static_cast<long>(std::ceil(region.width() / g)));
    ny_ = std::max(1L, static_cast<long>(std::ceil(region.height() / g)));
    cells_.assign(static_cast<size_t>(nx_ * ny_), 0);
    const double rc = g * std::sqrt(0.5);  // centre to corner of a cell
    for (size_t j = 0; j < threats.size(); ++j) mark_disc(threats[j].position, std::sqrt(need2_[j]), rc, 0);
    mark_disc(target, capture_need_, rc, 2);
    if (keep_in_field_) {
      for (long cy = 0; cy < ny_; ++cy)
        for (long cx = 0; cx < nx_; ++cx) {
          const double x0 = region.x_min + cx * g, y0 = region.y_min + cy * g, x1 = x0 + g, y1 = y0 + g;
          uint8_t s = 0;
          if (x1 < inner_.x_min || x0 > inner_.x_max || y1 < inner_.y_min || y0 > inner_.y_max)
            s = 2;
          else if (!(x0 >= inner_.x_min && x1 <= inner_.x_max && y0 >= inner_.y_min && y1 <= inner_.y_max))
            s = 1;
          uint8_t& c = cells_[static_cast<size_t>(cy * nx_ + cx)];
          c = static_cast<uint8_t>((c & ~3) | std::max<uint8_t>(c & 3, s));
        }
    }
  }

  bool ok(const Vec2& p, bool capture) const {
    const double fx = (p.x() - region_.x_min) / g_, fy = (p.y() - region_.y_min) / g_;
    if (fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_) {
      const uint8_t c = cells_[static_cast<size_t>(static_cast<long>(fy) * nx_ + static_cast<long>(fx))];
      const int space = c & 3, cap = (c >> 2) & 3;
      if (space == 2 || (capture && cap == 2)) return false;
      if (space == 1 && !exact_space(p)) return false;
      if (capture && cap == 1 && !exact_capture(p)) return false;
      return true;
    }
    return exact_space(p) && (!capture || exact_capture(p));
  }

 private:
  bool exact_space(const Vec2& p) const {
    for (size_t j = 0; j < threats_.size(); ++j)
      if ((p - threats_[j].position).squaredNorm() < need2_[j]) return false;
    return !keep_in_field_ || inner_.contains(p);
  }
  bool exact_capture(const Vec2& p) const { return (p - target_).squaredNorm() >= capture_need_ * capture_need_; }

  // Raises the state (bits at `shift`) of cells near a disc: blocked when the whole cell is
  // inside it, mixed when part may be.
  void mark_disc(const Vec2& c, double r, double rc, int shift) {
    const long x0 = std::max(0L, static_cast<long>(std::floor((c.x() - r - rc - region_.x_min) / g_)));
    const long x1 = std::min(nx_ - 1, static_cast<long>(std::floor((c.x() + r + rc - region_.x_min) / g_)));
    const long y0 = std::max(0L, static_cast<long>(std::floor((c.y() - r - rc - region_.y_min) / g_)));
    const long y1 = std::min(ny_ - 1, static_cast<long>(std::floor((c.y() + r + rc - region_.y_min) / g_)));
    for (long cy = y0; cy <= y1; ++cy)
      for (long cx = x0; cx <= x1; ++cx) {
        const Vec2 m(region_.x_min + (cx + 0.5) * g_, region_.y_min + (cy + 0.5) * g_);
        const double d = (m - c).norm();
        const uint8_t s = d + rc < r ? 2 : (d - rc < r ? 1 : 0);
        uint8_t& cell = cells_[static_cast<size_t>(cy * nx_ + cx)];
        const uint8_t old = (cell >> shift) & 3;
        if (s > old) cell = static_cast<uint8_t>((cell & ~(3 << shift)) | (s << shift));
      }
  }

  const std::vector<Threat>& threats_;
  Vec2 target_;
  bool keep_in_field_;
  double g_;
  Rect region_;
  Rect inner_;
  std::vector<double> need2_;
  double capture_need_ = 0.0;
  long nx_ = 0, ny_ = 0;
  std::vector<uint8_t> cells_;  // bits 0-1: discs and field, bits 2-3: capture disc; 0 free, 1 mixed, 2 blocked
};

// A lattice link from heading k: to the state (i + di, j + dj, k2), `offsets` its check samples
// relative to the start position (its end last, its start left out).
struct Primitive {
  int di = 0, dj = 0, k2 = 0;
  double length = 0.0;
  Link link;  // from the origin
  std::vector<Vec2> offsets;
};

constexpr double kMaxStates = 150000.0;
constexpr double kPruneSlack = 0.02;  // a link is left out when a chain of others reaches its state within 2%

// The lattice of one query and its links (see find_safe_flyable_path for the resolution).
struct Roadmap {
  double R = 0.0, step = 0.0, c = 0.0, h = 0.0, reach = 0.0, start_reach = 0.0, x0 = 0.0, y0 = 0.0;
  int K = 0;
  long nx = 0, ny = 0, N = 0;
  Vec2 target = Vec2::Zero();
  std::vector<std::vector<Primitive>> prims;  // per heading
  std::string resolution;
  std::optional<FreeSpace> free;

  Pose node_pose(long n) const {
    n %= N;
    const long k = n % K, ij = n / K;
    return Pose{Vec2(x0 + (ij % nx) * c, y0 + (ij / nx) * c), k * step};
  }
  // A link is clear when every check sample is (see FreeSpace). The goal link's straight leg
  // is checked from the target back, where a blocked target is blocked, and without the
  // capture disc: on it the distance to the target only falls, so it may end inside.
  bool link_clear(const Link& l, bool goal) const {
    Pose q = l.from;
    for (int i = 0; i < l.count; ++i) {
      const Piece& pc = l.pieces[i];
      if (goal && pc.turn == 0) {
        const Vec2 u(std::cos(q.psi), std::sin(q.psi));
        const long n = std::max(1L, static_cast<long>(std::ceil(pc.length / h - 1e-9)));
        for (long k = 0; k < n; ++k)
          if (!free->ok(target - (pc.length * k / n) * u, false)) return false;
      } else if (!for_each_sample(q, pc, R, h, [&](const Vec2& p) { return free->ok(p, true); })) {
        return false;
      }
      q = along(q, pc.turn, pc.length, R);
    }
    return true;
  }
  // The start pose to every lattice state near it (reach enough for a turn about at R): for
  // each Dubins shortest link of length <= start_reach + pi R that want(state, length)
  // accepts and that is clear, take(state, link).
  template <class Want, class Take>
  void for_each_start_link(const Pose& start, Want&& want, Take&& take) const {
    const long i0 = std::max(0L, static_cast<long>(std::floor((start.p.x() - start_reach - x0) / c)));
    const long i1 = std::min(nx - 1, static_cast<long>(std::ceil((start.p.x() + start_reach - x0) / c)));
    const long j0 = std::max(0L, static_cast<long>(std::floor((start.p.y() - start_reach - y0) / c)));
    const long j1 = std::min(ny - 1, static_cast<long>(std::ceil((start.p.y() + start_reach - y0) / c)));
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) {
        const Vec2 p(x0 + i * c, y0 + j * c);
        if ((p - start.p).norm() > start_reach) continue;
        for (int k = 0; k < K; ++k) {
          const long n = (j * nx + i) * K + k;
          auto l = dubins_shortest(start, {p, k * step}, R);
          if (!l || l->length > start_reach + M_PI * R) continue;
          if (!want(n, l->length) || !link_clear(*l, false)) continue;
          take(n, *l);
        }
      }
  }
};

inline void check_oracle_options(const cti::Rect& field, const OracleOptions& o) {
  if (!(o.radius > 0.0) || !std::isfinite(o.radius)) throw std::invalid_argument("oracle: radius must be > 0");
  if (!(o.clearance_margin >= 0.0) || !(o.capture_radius >= 0.0) || !(o.cell >= 0.0))
    throw std::invalid_argument("oracle: clearance_margin, capture_radius and cell must be >= 0");
  if (o.headings < 4) throw std::invalid_argument("oracle: headings must be >= 4");
  if (!(field.width() > 0.0) || !(field.height() > 0.0)) throw std::invalid_argument("oracle: empty field");
}

inline Roadmap build_roadmap(const Vec2& target, const std::vector<Threat>& threats, const cti::Rect& field,
                             const OracleOptions& o) {
  Roadmap rm;
  const double R = rm.R = o.radius;
  const int K = rm.K = o.headings;
  const double step = rm.step = kTwoPi / K;
  rm.target = target;

  // The lattice covers the field, and a border around it when the path may leave the field.
  Rect lat = field;
  if (!o.keep_in_field) {
    const double pad = std::min(2.0 * R, 0.25 * std::max(field.width(), field.height()));
    lat = {field.x_min - pad, field.y_min - pad, field.x_max + pad, field.y_max + pad};
  }
  double c = o.cell > 0.0 ? o.cell : std::max(std::min(R, field.diagonal() / 60.0), R * step / 17.0);
  const double c_states = std::sqrt(lat.width() * lat.height() * K / kMaxStates);
  c = std::max(c, c_states);
  rm.c = c;
  const double h = rm.h = std::min(c, R) / 8.0;  // check spacing
  const double reach = rm.reach = std::min(R * step + 3.0 * c, 24.0 * c);
  const int M = static_cast<int>(std::ceil(reach / c));
  const long nx = rm.nx = static_cast<long>(std::floor(lat.width() / c)) + 1;
  const long ny = rm.ny = static_cast<long>(std::floor(lat.height() / c)) + 1;
  rm.x0 = lat.x_min + 0.5 * (lat.width() - (nx - 1) * c);
  rm.y0 = lat.y_min + 0.5 * (lat.height() - (ny - 1) * c);
  rm.N = nx * ny * K;
  // Links between lattice states: every Dubins shortest path of length <= reach, less those
  // that a chain of shorter ones reaches within kPruneSlack (a DP over the candidates in order
  // of length). With K a multiple of 4 those from the first quarter of headings are turned.
  struct Cand {
    int k, di, dj, k2;
    Link link;
  };
  std::vector<Cand> cands;
  const int k_gen = K % 4 == 0 ? K / 4 : K;
  for (int k = 0; k < k_gen; ++k)
    for (int di = -M; di <= M; ++di)
      for (int dj = -M; dj <= M; ++dj) {
        if ((di * di + dj * dj) * c * c > reach * reach) continue;
        for (int k2 = 0; k2 < K; ++k2) {
          if (di == 0 && dj == 0 && k2 == k) continue;
          auto l = dubins_shortest({Vec2::Zero(), k * step}, {Vec2(di * c, dj * c), k2 * step}, R);
          if (l && l->length <= reach) cands.push_back({k, di, dj, k2, *l});
        }
      }
  if (k_gen != K) {
    const size_t base = cands.size();
    for (int q = 1; q < 4; ++q)
      for (size_t i = 0; i < base; ++i) {
        Cand r = cands[i];
        for (int t = 0; t < q; ++t) std::swap(r.di, r.dj), r.di = -r.di;
        r.k = (r.k + q * K / 4) % K, r.k2 = (r.k2 + q * K / 4) % K;
        r.link.from.psi = r.k * step;
        cands.push_back(r);
      }
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Cand& a, const Cand& b) { return a.link.length < b.link.length; });
  auto key = [&](int k, int di, int dj, int k2) {
    return ((static_cast<int64_t>(k) * (2 * M + 1) + (di + M)) * (2 * M + 1) + (dj + M)) * K + k2;
  };
  std::unordered_map<int64_t, double> best_chain;
  std::vector<std::vector<Primitive>>& prims = rm.prims;
  prims.assign(static_cast<size_t>(K), {});
  for (const Cand& x : cands) {
    double chain = std::numeric_limits<double>::infinity();
    for (const Primitive& a : prims[static_cast<size_t>(x.k)]) {
      const int ri = x.di - a.di, rj = x.dj - a.dj;
      if (std::abs(ri) > M || std::abs(rj) > M) continue;
      auto it = best_chain.find(key(a.k2, ri, rj, x.k2));
      if (it != best_chain.end()) chain = std::min(chain, a.length + it->second);
    }
    const bool keep = chain > (1.0 + kPruneSlack) * x.link.length;
    best_chain[key(x.k, x.di, x.dj, x.k2)] = keep ? x.link.length : chain;
    if (!keep) continue;
    Primitive p;
    p.di = x.di, p.dj = x.dj, p.k2 = x.k2, p.length = x.link.length, p.link = x.link;
    sample_link(p.link, R, h, p.offsets, false);
    prims[static_cast<size_t>(x.k)].push_back(std::move(p));
  }
  size_t links_min = std::numeric_limits<size_t>::max(), links_max = 0;
  for (const auto& v : prims) links_min = std::min(links_min, v.size()), links_max = std::max(links_max, v.size());

  {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "lattice %.3g m x %d headings (%ldx%ld positions%s), Dubins links of <= %.3g m (%zu-%zu a state), "
                  "checks every %.3g m",
                  c, K, nx, ny, o.keep_in_field ? "" : ", field and border", reach, links_min, links_max, h);
    rm.resolution = buf;
  }

  const double start_reach = rm.start_reach = std::max(reach, 2.0 * R + 2.0 * c);
  const double bitmap_pad = o.keep_in_field ? 2.0 * h : start_reach + 3.0 * R;
  const Rect region{lat.x_min - bitmap_pad, lat.y_min - bitmap_pad, lat.x_max + bitmap_pad, lat.y_max + bitmap_pad};
  double g = h;
  g = std::max(g, std::sqrt(region.width() * region.height() / 4e6));  // at most ~4M bitmap cells
  rm.free.emplace(threats, field, target, o, h, region, g);
  return rm;

}

}  // namespace reach_detail

// A path from (start, start_heading) to `target` whose turns all have radius >= o.radius, that
// stays o.clearance_margin outside every threat's lethal radius (every threat counts, whatever
// its detection), inside `field` with keep_in_field, and outside o.capture_radius of the target
// until its final straight leg; or found = false when the lattice holds none. The lattice:
// spacing `cell` (see OracleOptions), x o.headings headings, links the Dubins shortest paths of
// length <= R * 2 pi / headings + 3 cells (at most 24 cells) less those a chain of shorter
// links reaches within 2%; the start is linked to every state within max(that, 2R + 2 cells);
// checks every min(cell, R) / 8. Without keep_in_field the lattice reaches min(2R, a quarter of
// the field) beyond the field. A start within the capture radius is found with no flight (the
// samples {start, target}). Throws std::invalid_argument for options it cannot use, and
// std::logic_error if its own path fails the exact check of its dense samples (a bug).
inline OracleResult find_safe_flyable_path(const Vec2& start, double start_heading, const Vec2& target,
                                           const std::vector<Threat>& threats, const cti::Rect& field,
                                           const OracleOptions& o) {
  using namespace reach_detail;
  check_oracle_options(field, o);
  const Roadmap rm = build_roadmap(target, threats, field, o);
  const double R = rm.R;
  const int K = rm.K;
  const long N = rm.N, nx = rm.nx, ny = rm.ny;
  const double c = rm.c;
  const auto& prims = rm.prims;
  const FreeSpace& free = *rm.free;
  const long layers = o.through_loop ? 2 : 1;  // layer 1: the loop has been flown
  auto node_pose = [&](long n) { return rm.node_pose(n); };
  auto link_clear = [&](const Link& l, bool goal) { return rm.link_clear(l, goal); };
  OracleResult res;
  res.cell = c;
  res.resolution = rm.resolution;

  if ((start - target).norm() <= o.capture_radius) {
    // Already captured: the mission is over where it starts.
    res.found = true, res.samples = {start, target}, res.length = 0.0;
    res.resolution += "; start within the capture radius";
    return res;
  }
  const Pose start_pose{start, start_heading};
  if (!free.ok(start, true)) {
    res.resolution += "; start not clear";
    return res;
  }

  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(static_cast<size_t>(layers * N), inf);
  std::vector<int> pred(static_cast<size_t>(layers * N), -2);  // -1: linked from the start
  std::vector<int> via(static_cast<size_t>(layers * N), -1);   // primitive index, start link index, or loop side
  std::vector<char> closed(static_cast<size_t>(layers * N), 0);
  auto loop_link = [&](const Pose& at, int side) {
    Link l;
    l.from = at;
    l.pieces[0] = {side, kTwoPi * R};
    l.count = 1;
    l.length = kTwoPi * R;
    l.word = "loop";
    return l;
  };
  std::vector<Link> start_links;
  using Entry = std::pair<double, long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto heuristic = [&](const Vec2& p) { return (target - p).norm(); };

  double best_goal = inf;
  long goal_from = -2;
  Link goal_link;
  auto try_goal = [&](const Pose& pose, double g0, long from) {
    for (int turn : {1, -1}) {
      auto l = turn_then_straight(pose, target, R, turn);
      if (!l || g0 + l->length >= best_goal) continue;
      if (link_clear(*l, true)) best_goal = g0 + l->length, goal_from = from, goal_link = *l;
    }
  };

  if (!o.through_loop) try_goal(start_pose, 0.0, -1);
  rm.for_each_start_link(
      start_pose,
      [&](long n, double length) {
        return length < dist[static_cast<size_t>(n)] && length + heuristic(rm.node_pose(n).p) < best_goal;
      },
      [&](long n, const Link& l) {
        dist[static_cast<size_t>(n)] = l.length, pred[static_cast<size_t>(n)] = -1;
        via[static_cast<size_t>(n)] = static_cast<int>(start_links.size());
        start_links.push_back(l);
        open.push({l.length + heuristic(rm.node_pose(n).p), n});
      });

  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[static_cast<size_t>(u)]) continue;
    if (f >= best_goal) break;
    closed[static_cast<size_t>(u)] = 1;
    ++res.expanded;
    const double gu = dist[static_cast<size_t>(u)];
    const Pose pu = node_pose(u);
    const long layer = u / N, base = layer * N;
    if (!o.through_loop || layer == 1) try_goal(pu, gu, u);
    if (o.through_loop && layer == 0) {
      // The loop at this state, either way round, into layer 1 at the same state.
      const long w = u + N;
      for (int side : {1, -1}) {
        const double gw = gu + kTwoPi * R;
        if (closed[static_cast<size_t>(w)] || gw >= dist[static_cast<size_t>(w)] || gw + heuristic(pu.p) >= best_goal) continue;
        if (!link_clear(loop_link(pu, side), false)) continue;
        dist[static_cast<size_t>(w)] = gw, pred[static_cast<size_t>(w)] = static_cast<int>(u);
        via[static_cast<size_t>(w)] = side;
        open.push({gw + heuristic(pu.p), w});
      }
    }
    const long k = u % K, iu = ((u % N) / K) % nx, ju = ((u % N) / K) / nx;
    const auto& ps = prims[static_cast<size_t>(k)];
    for (size_t pi = 0; pi < ps.size(); ++pi) {
      const Primitive& pr = ps[pi];
      const long iv = iu + pr.di, jv = ju + pr.dj;
      if (iv < 0 || jv < 0 || iv >= nx || jv >= ny) continue;
      const long v = base + (jv * nx + iv) * K + pr.k2;
      if (closed[static_cast<size_t>(v)]) continue;
      const double gv = gu + pr.length;
      const Vec2 pv(rm.x0 + iv * c, rm.y0 + jv * c);
      if (gv >= dist[static_cast<size_t>(v)] || gv + heuristic(pv) >= best_goal) continue;
      bool clear = true;
      for (const Vec2& off : pr.offsets)
        if (!free.ok(pu.p + off, true)) {
          clear = false;
          break;
        }
      if (!clear) continue;
      dist[static_cast<size_t>(v)] = gv, pred[static_cast<size_t>(v)] = static_cast<int>(u);
      via[static_cast<size_t>(v)] = static_cast<int>(pi);
      open.push({gv + heuristic(pv), v});
    }
  }
  if (goal_from == -2) return res;

  // The links from the start to the target, then dense samples along them.
  std::vector<Link> chain{goal_link};
  for (long n = goal_from; n >= 0;) {
    const long p = pred[static_cast<size_t>(n)];
    if (p == -1) {
      chain.push_back(start_links[static_cast<size_t>(via[static_cast<size_t>(n)])]);
      break;
    }
    if (n >= N && p < N) {  // the loop
      chain.push_back(loop_link(node_pose(p), via[static_cast<size_t>(n)]));
      n = p;
      continue;
    }
    Link l = prims[static_cast<size_t>(p % K)][static_cast<size_t>(via[static_cast<size_t>(n)])].link;
    l.from = node_pose(p);
    chain.push_back(l);
    n = p;
  }
  std::reverse(chain.begin(), chain.end());
  const double dense = std::min(R / 100.0, c / 10.0);
  res.samples.push_back(start);
  for (const Link& l : chain) sample_link(l, R, dense, res.samples, false), res.length += l.length;
  res.samples.back() = target;
  res.found = true;

  // The samples lie on the path, so each must meet the constraints exactly (a bug otherwise).
  const double eps = 1e-9 * (1.0 + field.diagonal());
  bool final_leg = false;
  for (size_t i = 0; i < res.samples.size(); ++i) {
    const Vec2& p = res.samples[i];
    for (const Threat& t : threats)
      if ((p - t.position).norm() < t.lethal_radius + o.clearance_margin - eps)
        throw std::logic_error("reachability oracle: its path enters threat " + t.id + "'s clearance");
    if (o.keep_in_field && !field.contains(p, eps))
      throw std::logic_error("reachability oracle: its path leaves the field");
    const bool inside_capture = (p - target).norm() < o.capture_radius - eps;
    if (inside_capture) final_leg = true;
    if (final_leg && (p - target).norm() > o.capture_radius + eps)
      throw std::logic_error("reachability oracle: its path passes through the capture disc before its end");
  }
  return res;
}

// The lengths of the paths find_safe_flyable_path's lattice holds from (start, start_heading)
// to `target`, not only the shortest: paths may wander, circle and cross themselves, under the
// same rules (turns >= R, clear by the margin, in the field, outside the capture disc until
// the final leg). Each length is exact (the sum of the path's links); lengths are kept to
// one per `bin` metres at each lattice state, so two paths whose lengths differ by less than
// that may be represented by one. Paths longer than max_length are not followed.
struct ReachableLengths {
  std::vector<double> lengths;  // ascending, at most one per bin
  double bin = 0.0, max_length = 0.0;
  std::string resolution;
  long entries = 0;  // (state, length bin) pairs reached
};

inline ReachableLengths reachable_lengths(const Vec2& start, double start_heading, const Vec2& target,
                                          const std::vector<Threat>& threats, const cti::Rect& field,
                                          const OracleOptions& o, double max_length, double bin) {
  using namespace reach_detail;
  check_oracle_options(field, o);
  if (!(bin > 0.0) || !(max_length > 0.0) || max_length / bin > 1e5)
    throw std::invalid_argument("oracle: bin and max_length must be > 0, with at most 1e5 bins");
  const Roadmap rm = build_roadmap(target, threats, field, o);
  ReachableLengths out;
  out.bin = bin, out.max_length = max_length;
  char buf[160];
  std::snprintf(buf, sizeof buf, "; lengths to %.3g m in bins of %.3g m", max_length, bin);
  out.resolution = rm.resolution + buf;
  const Pose start_pose{start, start_heading};
  if (!rm.free->ok(start, true)) return out;
  const long B = static_cast<long>(std::ceil(max_length / bin)) + 1;
  const long N = rm.N;
  auto bin_of = [&](double L) { return static_cast<long>(L / bin); };
  // Per (state, bin): reached (a bit); the exact length travels with the state in its bin's
  // bucket.
  std::vector<std::uint64_t> seen(static_cast<size_t>((N * B + 63) / 64), 0);
  std::vector<std::vector<std::pair<int, double>>> bucket(static_cast<size_t>(B));
  auto reach = [&](long n, double L) {
    if (!(L <= max_length)) return;
    const long b = bin_of(L);
    const size_t bit = static_cast<size_t>(n * B + b);
    if (seen[bit / 64] >> (bit % 64) & 1U) return;
    seen[bit / 64] |= std::uint64_t{1} << (bit % 64);
    ++out.entries;
    bucket[static_cast<size_t>(b)].push_back({static_cast<int>(n), L});
  };
  std::vector<char> goal_seen(static_cast<size_t>(B), 0);
  auto arrive = [&](double L) {
    if (!(L <= max_length)) return;
    char& done = goal_seen[static_cast<size_t>(bin_of(L))];
    if (done) return;
    done = 1;
    out.lengths.push_back(L);
  };
  // Clear links and goal links, each checked once per state.
  size_t most = 0;
  for (const auto& v : rm.prims) most = std::max(most, v.size());
  std::vector<signed char> clear(static_cast<size_t>(N) * most, -1);
  std::vector<std::array<double, 2>> goal(static_cast<size_t>(N), {std::nan(""), std::nan("")});
  std::vector<char> goal_done(static_cast<size_t>(N), 0);
  auto goal_lengths = [&](const Pose& p) {
    std::array<double, 2> g{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    int i = 0;
    for (int turn : {1, -1}) {
      auto l = turn_then_straight(p, target, rm.R, turn);
      if (l && rm.link_clear(*l, true)) g[static_cast<size_t>(i)] = l->length;
      ++i;
    }
    return g;
  };
  for (double gl : goal_lengths(start_pose)) arrive(gl);
  rm.for_each_start_link(start_pose, [](long, double) { return true; }, [&](long n, const Link& l) { reach(n, l.length); });
  for (long b = 0; b < B; ++b) {
    auto& here = bucket[static_cast<size_t>(b)];
    for (size_t e = 0; e < here.size(); ++e) {
      const long u = here[e].first;
      const double L = here[e].second;
      const Pose pu = rm.node_pose(u);
      if (!goal_done[static_cast<size_t>(u)]) goal[static_cast<size_t>(u)] = goal_lengths(pu), goal_done[static_cast<size_t>(u)] = 1;
      for (double gl : goal[static_cast<size_t>(u)]) arrive(L + gl);
      const long k = u % rm.K, iu = (u / rm.K) % rm.nx, ju = (u / rm.K) / rm.nx;
      const auto& ps = rm.prims[static_cast<size_t>(k)];
      for (size_t pi = 0; pi < ps.size(); ++pi) {
        const Primitive& pr = ps[pi];
        const long iv = iu + pr.di, jv = ju + pr.dj;
        if (iv < 0 || jv < 0 || iv >= rm.nx || jv >= rm.ny) continue;
        if (!(L + pr.length <= max_length)) continue;
        signed char& ok = clear[static_cast<size_t>(u) * most + pi];
        if (ok < 0) {
          ok = 1;
          for (const Vec2& off : pr.offsets)
            if (!rm.free->ok(pu.p + off, true)) {
              ok = 0;
              break;
            }
        }
        if (ok) reach((jv * rm.nx + iv) * rm.K + pr.k2, L + pr.length);
      }
    }
    here.clear();
    here.shrink_to_fit();
  }
  std::sort(out.lengths.begin(), out.lengths.end());
  return out;
}

}  // namespace cti::testing_support
