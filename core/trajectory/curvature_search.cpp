#include "core/trajectory/curvature_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/trajectory/start_turn.hpp"

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The automatic expansion budget: about 1-2 s on a 2,000-threat field (150,000 to 250,000
// expansions a second were measured there, on one core), and some 100 MB of states.
constexpr std::size_t kAutomaticExpansions = kAutomaticSearchExpansions;
constexpr int kInterruptEvery = 256;
// Straight step, left / right arcs of radius R, left / right arcs of radius 2 R. The 2 R arcs
// turn half as fast for the same step: without them every heading correction costs a full
// R-arc step, and fields whose gaps are narrow against R were found markedly less often.
constexpr int kPrimitives = 5;
constexpr std::int8_t kLink = -2;  // a node reached from the start by a stored link, not a primitive

// A state of the search: where the vehicle is, its heading, the cost so far, and how it got
// there (the parent's index and the primitive flown from it). The segment itself is rebuilt
// from the parent when the path is assembled: the same function of the same numbers, so bit
// for bit the segment that was checked, at a fraction of the memory.
struct Node {
  double x = 0.0, y = 0.0, psi = 0.0, g = 0.0, len = 0.0;
  std::int32_t parent = -1;
  std::int8_t primitive = -1;
};

struct Lattice {
  Rect region;
  double cell = 1.0;
  int headings = 16;
  std::int64_t nx = 1, ny = 1;

  Lattice(const Rect& r, double c, int h) : region(r), cell(c), headings(h) {
    nx = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(r.width() / c)));
    ny = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(r.height() / c)));
  }
  double states() const { return static_cast<double>(nx) * static_cast<double>(ny) * headings; }
  std::uint64_t key(double x, double y, double psi) const {
    const auto clamp = [](double v, std::int64_t n) {
      return std::min<std::int64_t>(n - 1, std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(v))));
    };
    const std::int64_t cx = clamp((x - region.x_min) / cell, nx), cy = clamp((y - region.y_min) / cell, ny);
    double a = std::fmod(psi, 2.0 * M_PI);
    if (a < 0.0) a += 2.0 * M_PI;
    const std::int64_t hb = std::min<std::int64_t>(headings - 1, static_cast<std::int64_t>(a / (2.0 * M_PI / headings)));
    return (static_cast<std::uint64_t>(cy * nx + cx)) * static_cast<std::uint64_t>(headings) + static_cast<std::uint64_t>(hb);
  }
};

enum class Outcome { Found, Exhausted, OverBudget };

class Search {
 public:
  Search(const Vec2& start, double heading, const Vec2& target, const Rect& field,
         SegmentExposureCache& cache, const CurvatureSearchOptions& o, const std::optional<TangentGoal>& goal = {})
      : start_(start), heading_(wrap_angle(heading)), target_(target), field_(field), cache_(cache),
        grid_(cache.grid()), o_(o), R_(o.radius), goal_(goal) {
    if (o.w_T > 0.0 && o.ranking_tail_tol > cache.tail_tol())
      ranking_.emplace(cache.threats(), cache.floor(), cache.rel_tol(), o.ranking_tail_tol);
    scale_ = std::max({1.0, std::abs(field.x_min), std::abs(field.x_max), std::abs(field.y_min),
                       std::abs(field.y_max), start.cwiseAbs().maxCoeff(), target.cwiseAbs().maxCoeff()});
    tol_ = 1e-9 * scale_;
    // A hair above the margin: the assembled path merges primitives into longer segments,
    // which round differently; the final check is against the margin itself.
    margin_ = o.clearance_margin + 1e-9 * std::max(R_, scale_);
    if (o.keep_in_field) {
      region_ = field;
    } else {
      Rect box{std::min({field.x_min, start.x(), target.x()}), std::min({field.y_min, start.y(), target.y()}),
               std::max({field.x_max, start.x(), target.x()}), std::max({field.y_max, start.y(), target.y()})};
      const double pad = 2.0 * R_ + 0.1 * box.diagonal();
      region_ = Rect{box.x_min - pad, box.y_min - pad, box.x_max + pad, box.y_max + pad};
    }
    // Ordering weight of length. With w_L = 0 the ranking is by exposure; a tiny length weight
    // keeps equal-exposure states ordered by progress (and the heuristic non-zero).
    wl_ = o.w_L > 0.0 ? o.w_L : (o.w_T > 0.0 ? 1e-12 * o.w_T : 1.0);
  }

  const Rect& region() const { return region_; }

  double automatic_cell() const {
    const double area = region_.width() * region_.height();
    int n = 0;
    double radii = 0.0;
    for (const Threat& t : grid_.threats()) {
      const double reach = t.lethal_radius + o_.clearance_margin;
      if (t.position.x() + reach < region_.x_min || t.position.x() - reach > region_.x_max ||
          t.position.y() + reach < region_.y_min || t.position.y() - reach > region_.y_max)
        continue;
      ++n;
      radii += reach;
    }
    // Half the typical free gap between neighbouring discs resolves the passages between
    // them; the mean spacing a stands for the distance between neighbours.
    const double a = std::sqrt(area / std::max(n, 1));
    const double mean_reach = n > 0 ? radii / n : 0.0;
    const double free_gap = std::max(a - 2.0 * mean_reach, a / 16.0);
    return std::max(std::min(0.5 * free_gap, region_.diagonal() / 16.0), finest_automatic_cell());
  }
  // The finest first cell whose lattice over the region stays within max_lattice_states.
  double finest_automatic_cell() const {
    return std::sqrt(region_.width() * region_.height() * o_.headings / static_cast<double>(o_.max_lattice_states));
  }

  // Clearance of a point (start, target).
  double point_clearance(const Vec2& p) const {
    return grid_.nearest_to_point(p).value;
  }

  // The direct shot from the start, before any lattice.
  bool try_start_shot() {
    Node s;
    s.x = start_.x(), s.y = start_.y(), s.psi = heading_;
    nodes_.assign(1, s);
    step_ = 0.0;
    return try_shot(0);
  }

  // start_links: besides the start itself, seed the lattice with every pose on it within
  // 2R + 2 cells of the start (cell centres x heading bins) that a clear turn-line-turn
  // (Dubins CSC at R) reaches. A vehicle with a large R is committed to its first turn for a
  // long way; the primitives reach those poses only through the keys they happen to hit
  // first, the links reach them exactly.
  Outcome run(double cell, std::size_t budget, bool start_links = false) {
    const Lattice lat(region_, cell, o_.headings);
    step_ = 1.5 * cell;  // longer than a cell's diagonal: a straight step always leaves its cell
    nodes_.clear();
    struct Entry {
      double f;
      std::int32_t id;
      bool operator>(const Entry& e) const { return f > e.f || (f == e.f && id > e.id); }
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    struct Seen {
      double g = kInf;
      bool closed = false;
    };
    // Looked up only, never iterated: the order of its buckets cannot reach the result.
    std::unordered_map<std::uint64_t, Seen> seen;
    // With a length window, states are kept apart by their length too (bins of a step), so
    // that a cell can be passed again on a longer way round.
    const double bin = 1.5 * cell;
    const std::uint64_t bins = timed_ ? static_cast<std::uint64_t>(std::min(1e6, std::ceil(o_.max_length / bin) + 1.0)) : 1;
    const auto key_of = [&](double x, double y, double psi, double len) {
      const std::uint64_t k = lat.key(x, y, psi);
      return timed_ ? k * bins + std::min<std::uint64_t>(bins - 1, static_cast<std::uint64_t>(len / bin)) : k;
    };
    Node s;
    s.x = start_.x(), s.y = start_.y(), s.psi = heading_;
    nodes_.push_back(s);
    links_.clear();
    seen[key_of(s.x, s.y, s.psi, 0.0)].g = 0.0;
    open.push({priority(0.0, 0.0, start_), 0});
    if (start_links) {
      const double reach = 2.0 * R_ + 2.0 * cell;
      const std::int64_t i0 = static_cast<std::int64_t>(std::floor((start_.x() - reach - region_.x_min) / cell));
      const std::int64_t j0 = static_cast<std::int64_t>(std::floor((start_.y() - reach - region_.y_min) / cell));
      const std::int64_t n = static_cast<std::int64_t>(std::ceil(2.0 * reach / cell)) + 1;
      for (std::int64_t j = std::max<std::int64_t>(0, j0); j < std::min(lat.ny, j0 + n); ++j)
        for (std::int64_t i = std::max<std::int64_t>(0, i0); i < std::min(lat.nx, i0 + n); ++i) {
          Node c;
          c.x = region_.x_min + (static_cast<double>(i) + 0.5) * cell;
          c.y = region_.y_min + (static_cast<double>(j) + 0.5) * cell;
          if ((Vec2(c.x, c.y) - start_).norm() > reach) continue;
          for (int k = 0; k < o_.headings; ++k) {
            c.psi = wrap_angle((k + 0.5) * 2.0 * M_PI / o_.headings);
            std::vector<PathSegment> segs = csc(s, c);
            if (segs.empty()) continue;
            double len = 0.0, g = 0.0;
            for (const PathSegment& sg : segs) {
              len += segment_length(sg);
              g += wl_ * segment_length(sg) + (o_.w_T > 0.0 ? o_.w_T * ranking().segment(sg) : 0.0);
            }
            if (timed_ && !(len + (target_ - Vec2(c.x, c.y)).norm() <= o_.max_length)) continue;
            Seen& here = seen[key_of(c.x, c.y, c.psi, len)];
            if (!(g < here.g)) continue;
            here.g = g;
            Node d = c;
            d.g = g, d.len = len, d.parent = 0, d.primitive = kLink;
            nodes_.push_back(d);
            const auto id = static_cast<std::int32_t>(nodes_.size() - 1);
            links_[id] = std::move(segs);
            open.push({priority(g, len, Vec2(c.x, c.y)), id});
          }
        }
    }
    while (!open.empty()) {
      const Entry e = open.top();
      open.pop();
      const Node n = nodes_[e.id];
      Seen& here = seen[key_of(n.x, n.y, n.psi, n.len)];
      if (here.closed) continue;
      here.closed = true;
      if (expansions_ >= budget) return Outcome::OverBudget;
      ++expansions_;
      if (o_.interrupt && expansions_ % kInterruptEvery == 0) o_.interrupt();
      // The start's own shot was tried before the first lattice.
      if (e.id != 0 && try_shot(e.id)) return Outcome::Found;
      for (int k = 0; k < kPrimitives; ++k) {
        double psi_end = n.psi;
        const PathSegment seg = primitive(n, k, &psi_end);
        const Vec2 end = segment_end(seg);
        const double len = segment_length(seg);
        const double g_lower = n.g + wl_ * len;
        // No way on from here is short enough: every way is at least the straight line.
        if (timed_ && !(n.len + len + (target_ - end).norm() <= o_.max_length)) continue;
        const std::uint64_t key = key_of(end.x(), end.y(), psi_end, n.len + len);
        const auto it = seen.find(key);
        if (it != seen.end() && (it->second.closed || !(g_lower < it->second.g))) continue;
        if (!inside(seg) || !capture_ok(seg) || !clear(seg)) continue;
        const double g = g_lower + (o_.w_T > 0.0 ? o_.w_T * ranking().segment(seg) : 0.0);
        Seen& child = it != seen.end() ? it->second : seen[key];
        if (!(g < child.g)) continue;
        child.g = g;
        Node c;
        c.x = end.x(), c.y = end.y(), c.psi = psi_end, c.g = g, c.len = n.len + len;
        c.parent = e.id;
        c.primitive = static_cast<std::int8_t>(k);
        if (nodes_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
          return Outcome::OverBudget;
        nodes_.push_back(c);
        open.push({priority(g, c.len, end), static_cast<std::int32_t>(nodes_.size() - 1)});
      }
    }
    return Outcome::Exhausted;
  }

  std::size_t expansions() const { return expansions_; }
  FlownPath take_path() { return std::move(path_); }

 private:
  // The open list's order. Without a length window A*'s g + h. With one, the states whose
  // straight way on would come nearest to the shortest length allowed come first (a state
  // whose straight way on is already long enough ranks by its cost): the search lengthens
  // its way where the field lets it, instead of exhausting every shorter way first.
  double priority(double g, double len, const Vec2& p) const {
    if (!timed_) return g + heuristic(p);
    return wl_ * std::max(0.0, o_.min_length - (len + (target_ - p).norm())) + 1e-6 * (g + heuristic(p));
  }
  double heuristic(const Vec2& p) const {
    if (goal_) return wl_ * std::max(0.0, (goal_->centre - p).norm() - goal_->radius);
    return wl_ * (target_ - p).norm();
  }
  // The exposures the search ranks by (the returned path's are the caller's cache's).
  SegmentExposureCache& ranking() { return ranking_ ? *ranking_ : cache_; }

  // Primitive k from state n; its end heading in *psi_end. Arcs turn by step / rho but at
  // least one heading bin, at most a quarter turn: an arc that stayed in its heading bin would
  // land in a key the straight step from the same state claims first (it is cheaper), and
  // a large turn radius could then never accumulate a turn (a radius far below the cell turns
  // within the cell and changes the heading bin instead of leaving the cell).
  PathSegment primitive(const Node& n, int k, double* psi_end) const {
    const Vec2 p(n.x, n.y), u(std::cos(n.psi), std::sin(n.psi));
    if (k == 0) {
      *psi_end = n.psi;
      return LineSegment{p, p + step_ * u};
    }
    const double rho = k <= 2 ? R_ : 2.0 * R_;
    const double sigma = k % 2 == 1 ? 1.0 : -1.0;
    const double sweep = sigma * std::min(std::max(step_ / rho, 2.0 * M_PI / o_.headings), 0.5 * M_PI);
    *psi_end = wrap_angle(n.psi + sweep);
    return ArcSegment{p + sigma * rho * Vec2(-u.y(), u.x()), rho, n.psi - sigma * 0.5 * M_PI, sweep};
  }

  bool inside(const PathSegment& seg) const { return segment_inside(region_, seg, tol_); }

  // No closest approach to the target within the capture radius inside this segment (it
  // would count as arrival there); a pass at a join is no local minimum with continuous heading.
  bool capture_ok(const PathSegment& seg) {
    if (!(o_.capture_radius > 0.0)) return true;
    one_[0] = seg;
    return !(remaining_at_first_capture(one_, target_, o_.capture_radius) > 0.0);
  }

  // Clear of every lethal radius by the margin, exactly. Long lines (shots) are checked in
  // pieces from their start so that a blocked shot is rejected after a few small box
  // queries instead of one query over a box as large as the line.
  bool clear(const PathSegment& seg) const {
    if (const auto* l = std::get_if<LineSegment>(&seg)) {
      const Vec2 d = l->p1 - l->p0;
      const double piece = std::max(4.0 * std::max(step_, R_), 1e-3 * region_.diagonal());
      const int m = static_cast<int>(std::min(1e4, std::ceil(d.norm() / piece)));
      if (m > 1) {
        for (int i = 0; i < m; ++i) {
          const Vec2 a = l->p0 + (static_cast<double>(i) / m) * d;
          const Vec2 b = i + 1 == m ? l->p1 : Vec2(l->p0 + (static_cast<double>(i + 1) / m) * d);
          if (!(nearest_threat(grid_, LineSegment{a, b}).value >= margin_)) return false;
        }
        return true;
      }
    }
    return nearest_threat(grid_, seg).value >= margin_;
  }

  // The analytic shot from node id: a turn of radius R to the left or right until the heading
  // points at the target, then straight to it (shorter turn first). On success the whole
  // path is assembled, checked once more as a whole, and kept in path_.
  bool try_shot(std::int32_t id) {
    if (goal_) return try_circle_shot(id);
    const Node& n = nodes_[id];
    const Vec2 p(n.x, n.y);
    if (!((target_ - p).norm() > 0.0)) return false;
    std::vector<StartTurn> turns;
    const Vec2 left(-std::sin(n.psi), std::cos(n.psi));
    for (int side : {1, -1}) {
      // A target inside this side's turning circle has no tangent line (plan_start_turn would
      // throw, which costs more than the whole check where many states lie near the target).
      if ((target_ - (p + side * R_ * left)).norm() < R_) continue;
      try {
        turns.push_back(plan_start_turn(p, n.psi, target_, R_, side));
      } catch (const std::exception&) {
        continue;  // the target lies inside this side's turning circle
      }
      if (!turns.back().turns) break;  // already aimed: one shot, the line
    }
    std::stable_sort(turns.begin(), turns.end(), [](const StartTurn& a, const StartTurn& b) { return a.length < b.length; });
    for (const StartTurn& st : turns) {
      std::vector<PathSegment> shot;
      if (st.turns) {
        const Vec2 from = segment_end(st.arc);
        // A tangent line too short to carry a heading in floating point: no shot (the target
        // sits on the turning circle; a neighbouring state takes it).
        if (!((target_ - from).norm() > 1e-9 * R_)) continue;
        shot = {st.arc, LineSegment{from, target_}};
      } else {
        shot = {LineSegment{p, target_}};
      }
      if (timed_) {
        double total = n.len;
        for (const PathSegment& s : shot) total += segment_length(s);
        if (!(total >= o_.min_length && total <= o_.max_length)) continue;
      }
      bool ok = true;
      for (const PathSegment& s : shot) ok = ok && inside(s) && capture_ok(s);
      for (const PathSegment& s : shot) ok = ok && clear(s);
      if (!ok) continue;
      // Straightened paths are shorter: with a length window the lattice's own way is tried
      // after the straightened one, whose length assemble() checks.
      std::vector<PathSegment> smooth = shortcut(id);
      smooth.insert(smooth.end(), shot.begin(), shot.end());
      if (assemble(std::move(smooth))) return true;
      std::vector<PathSegment> segs = prefix(id);
      segs.insert(segs.end(), shot.begin(), shot.end());
      if (assemble(std::move(segs))) return true;
    }
    return false;
  }

  // The shot onto the goal circle from node id: a turn of radius R either way, then the line
  // tangent to both circles that joins the goal circle in its own direction of turn (the
  // outer tangent when both turn the same way, the inner one otherwise). The path ends where
  // the line touches the circle.
  bool try_circle_shot(std::int32_t id) {
    const Node& n = nodes_[id];
    const Vec2 p(n.x, n.y);
    const Vec2 nrm(-std::sin(n.psi), std::cos(n.psi));
    const double rho = goal_->radius, s2 = goal_->side;
    struct Option {
      double length;
      std::vector<PathSegment> segs;
    };
    std::vector<Option> options;
    for (double s1 : {1.0, -1.0}) {
      const Vec2 c0 = p + s1 * R_ * nrm;
      const Vec2 D = goal_->centre - c0;
      const double d = D.norm();
      // Tangent direction theta of a line leaving circle (c0, R, s1) and joining (c1, rho, s2):
      // with m its left normal, the tangent points are c0 - s1 R m and c1 - s2 rho m, so
      // m . D = s2 rho - s1 R. Of the two normals that satisfy it, the one whose line runs
      // forwards from the turn to the circle is the shot.
      const double q = s2 * rho - s1 * R_;
      if (!(d > std::abs(q)) || !(d > 0.0)) continue;
      const double base = std::atan2(D.y(), D.x());
      for (double sgn : {1.0, -1.0}) {
        const double phi = base + sgn * std::acos(q / d);
        const Vec2 m(std::cos(phi), std::sin(phi));
        const Vec2 u(m.y(), -m.x());  // m is u's left normal
        const Vec2 t0 = c0 - s1 * R_ * m, t1 = goal_->centre - s2 * rho * m;
        if (!((t1 - t0).dot(u) > 1e-9 * R_)) continue;  // the line must run forwards
        const double theta = std::atan2(u.y(), u.x());
        double w1 = std::fmod(s1 * (theta - n.psi), 2.0 * M_PI);
        if (w1 < 0.0) w1 += 2.0 * M_PI;
        if (w1 > 2.0 * M_PI - 1e-9) w1 = 0.0;
        w1 *= s1;
        Option o;
        const ArcSegment arc{c0, R_, n.psi - s1 * 0.5 * M_PI, w1};
        const Vec2 from = w1 != 0.0 ? segment_end(arc) : p;
        if (w1 != 0.0) o.segs.emplace_back(arc);
        o.segs.emplace_back(LineSegment{from, t1});
        o.length = 0.0;
        for (const PathSegment& sg : o.segs) o.length += segment_length(sg);
        options.push_back(std::move(o));
      }
    }
    std::stable_sort(options.begin(), options.end(), [](const Option& x, const Option& y) { return x.length < y.length; });
    for (Option& o : options) {
      bool ok = true;
      for (const PathSegment& sg : o.segs) ok = ok && inside(sg) && capture_ok(sg);
      for (const PathSegment& sg : o.segs) ok = ok && clear(sg);
      if (!ok) continue;
      end_ = segment_end(o.segs.back());
      std::vector<PathSegment> smooth = shortcut(id);
      smooth.insert(smooth.end(), o.segs.begin(), o.segs.end());
      if (assemble(std::move(smooth))) return true;
      std::vector<PathSegment> segs = prefix(id);
      segs.insert(segs.end(), o.segs.begin(), o.segs.end());
      if (assemble(std::move(segs))) return true;
    }
    return false;
  }

  // The way from node `from` to its child `to`: the primitive, or the stored link.
  std::vector<PathSegment> step_to(std::int32_t from, std::int32_t to) const {
    if (nodes_[to].primitive == kLink) return links_.at(to);
    double psi_end = 0.0;
    return {primitive(nodes_[from], nodes_[to].primitive, &psi_end)};
  }

  std::vector<PathSegment> prefix(std::int32_t id) const {
    std::vector<std::vector<PathSegment>> steps;
    for (std::int32_t i = id; nodes_[i].parent >= 0; i = nodes_[i].parent) steps.push_back(step_to(nodes_[i].parent, i));
    std::vector<PathSegment> out;
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) out.insert(out.end(), it->begin(), it->end());
    return out;
  }

  // The nodes from the start to id.
  std::vector<std::int32_t> chain(std::int32_t id) const {
    std::vector<std::int32_t> out;
    for (std::int32_t i = id; i >= 0; i = nodes_[i].parent) out.push_back(i);
    std::reverse(out.begin(), out.end());
    return out;
  }

  // The shortest clear turn-line-turn (Dubins CSC) from node a's state to node b's, both
  // turns of radius R; empty if none is clear.
  std::vector<PathSegment> csc(const Node& a, const Node& b) {
    const Vec2 p0(a.x, a.y), p1(b.x, b.y);
    auto nrm = [](double h) { return Vec2(-std::sin(h), std::cos(h)); };
    auto turn = [](double sigma, double from, double to) {
      double t = std::fmod(sigma * (to - from), 2.0 * M_PI);
      if (t < 0.0) t += 2.0 * M_PI;
      if (t > 2.0 * M_PI - 1e-9) t = 0.0;  // rounding of a turn of nothing
      return sigma * t;
    };
    struct Option {
      double length;
      std::vector<PathSegment> segs;
    };
    std::vector<Option> options;
    for (double s1 : {1.0, -1.0})
      for (double s2 : {1.0, -1.0}) {
        const Vec2 c0 = p0 + s1 * R_ * nrm(a.psi), c1 = p1 + s2 * R_ * nrm(b.psi);
        const Vec2 D = c1 - c0;
        const double d = D.norm();
        double theta = std::atan2(D.y(), D.x());
        if (s1 != s2) {
          if (!(d > 2.0 * R_)) continue;
          theta += s1 * std::asin(2.0 * R_ / d);
        } else if (!(d > 0.0)) {
          continue;
        }
        const double w1 = turn(s1, a.psi, theta), w2 = turn(s2, theta, b.psi);
        Option o;
        const ArcSegment arc1{c0, R_, a.psi - s1 * 0.5 * M_PI, w1};
        const ArcSegment arc2{c1, R_, theta - s2 * 0.5 * M_PI, w2};
        const Vec2 t0 = w1 != 0.0 ? segment_end(arc1) : p0;
        const Vec2 t1 = w2 != 0.0 ? segment_start(arc2) : p1;
        if (w1 != 0.0) o.segs.emplace_back(arc1);
        if ((t1 - t0).norm() > 1e-9 * R_) o.segs.emplace_back(LineSegment{t0, t1});
        if (w2 != 0.0) o.segs.emplace_back(arc2);
        o.length = 0.0;
        for (const PathSegment& s : o.segs) o.length += segment_length(s);
        options.push_back(std::move(o));
      }
    std::stable_sort(options.begin(), options.end(), [](const Option& x, const Option& y) { return x.length < y.length; });
    for (Option& o : options) {
      bool ok = !o.segs.empty();
      for (const PathSegment& s : o.segs) ok = ok && inside(s) && capture_ok(s);
      for (const PathSegment& s : o.segs) ok = ok && clear(s);
      if (ok) return std::move(o.segs);
    }
    return {};
  }

  // A CSC from node a to node b that is clear and cheaper than the lattice's way.
  std::vector<PathSegment> cheaper_csc(std::int32_t a, std::int32_t b) {
    std::vector<PathSegment> segs = csc(nodes_[a], nodes_[b]);
    if (segs.empty()) return segs;
    double cost = 0.0;
    for (const PathSegment& s : segs) cost += wl_ * segment_length(s) + (o_.w_T > 0.0 ? o_.w_T * ranking().segment(s) : 0.0);
    if (!(cost < nodes_[b].g - nodes_[a].g)) segs.clear();
    return segs;
  }

  // The lattice path to node id with detours shortened: from each node, the farthest later
  // node that a clear, cheaper CSC reaches, probed at 2, 4, 8, ... nodes ahead and then
  // bisected (a heuristic, O(n log n) checks: the lattice's path is kept where none is found).
  // Lattice paths zigzag between heading bins; this straightens them into long lines.
  std::vector<PathSegment> shortcut(std::int32_t id) {
    const std::vector<std::int32_t> c = chain(id);
    const int m = static_cast<int>(c.size()) - 1;
    std::vector<PathSegment> out;
    int i = 0;
    while (i < m) {
      int best = -1;
      std::vector<PathSegment> best_segs;
      int lo = i + 1, hi = -1;  // lo: last step known good (or the plain next node)
      for (int step = 2;; step *= 2) {
        const int j = std::min(i + step, m);
        std::vector<PathSegment> s = cheaper_csc(c[i], c[j]);
        if (s.empty()) {
          hi = j;
          break;
        }
        best = j, best_segs = std::move(s), lo = j;
        if (j == m) break;
      }
      while (hi > lo + 1) {
        const int j = (lo + hi) / 2;
        std::vector<PathSegment> s = cheaper_csc(c[i], c[j]);
        if (s.empty()) {
          hi = j;
        } else {
          best = j, best_segs = std::move(s), lo = j;
        }
      }
      if (best < 0) {
        const std::vector<PathSegment> way = step_to(c[i], c[i + 1]);
        out.insert(out.end(), way.begin(), way.end());
        i = i + 1;
      } else {
        out.insert(out.end(), best_segs.begin(), best_segs.end());
        i = best;
      }
    }
    return out;
  }

  // Merges consecutive collinear lines and arcs of one circle (loiter loops go on the long
  // lines), starts every line where the previous segment ends, and checks the result as a
  // whole against what the caller asked for; fills path_ when it holds.
  bool assemble(std::vector<PathSegment> segs) {
    std::vector<PathSegment> merged;
    for (PathSegment& s : segs) {
      if (!merged.empty()) {
        auto* bl = std::get_if<LineSegment>(&merged.back());
        auto* sl = std::get_if<LineSegment>(&s);
        if (bl != nullptr && sl != nullptr) {
          const Vec2 u = (bl->p1 - bl->p0).normalized(), v = (sl->p1 - sl->p0).normalized();
          if (u.dot(v) > 0.0 && std::abs(u.x() * v.y() - u.y() * v.x()) <= 1e-12) {
            bl->p1 = sl->p1;
            continue;
          }
        }
        auto* ba = std::get_if<ArcSegment>(&merged.back());
        auto* sa = std::get_if<ArcSegment>(&s);
        if (ba != nullptr && sa != nullptr && ba->radius == sa->radius && (ba->sweep > 0.0) == (sa->sweep > 0.0) &&
            (ba->centre - sa->centre).norm() <= 1e-9 * std::max(ba->radius, scale_) &&
            std::abs(ba->sweep + sa->sweep) < 2.0 * M_PI) {
          ba->sweep += sa->sweep;
          continue;
        }
      }
      merged.push_back(std::move(s));
    }
    for (std::size_t i = 1; i < merged.size(); ++i)
      if (auto* l = std::get_if<LineSegment>(&merged[i])) l->p0 = segment_end(merged[i - 1]);

    FlownPath out;
    double clearance = kInf;
    int nearest = -1;
    bool inside_region = true;
    for (const PathSegment& s : merged) {
      out.length += segment_length(s);
      const ThreatGrid::Nearest nt = nearest_threat(grid_, s);
      if (nt.index >= 0 && nt.value < clearance) clearance = nt.value, nearest = nt.index;
      out.inside_field = out.inside_field && segment_inside(field_, s, tol_);
      inside_region = inside_region && segment_inside(region_, s, tol_);
    }
    if (!(clearance >= o_.clearance_margin) || !inside_region || (o_.keep_in_field && !out.inside_field)) return false;
    if (timed_ && !(out.length >= o_.min_length && out.length <= o_.max_length)) return false;
    if (o_.capture_radius > 0.0 &&
        remaining_at_first_capture(merged, target_, o_.capture_radius) > 1e-9 * out.length)
      return false;
    const Vec2 end = goal_ ? end_ : target_;
    for (const PathSegment& s : merged) out.exposure += cache_.segment(s);
    out.flyable = true;
    out.clearance = clearance;
    if (nearest >= 0) out.nearest_threat = grid_.threats()[nearest].id;
    // Display waypoints: the start, where each straight part begins and ends, the target.
    out.waypoints.push_back(start_);
    for (const PathSegment& s : merged)
      if (const auto* l = std::get_if<LineSegment>(&s))
        for (const Vec2& q : {l->p0, l->p1})
          if ((q - out.waypoints.back()).norm() > tol_) out.waypoints.push_back(q);
    if ((out.waypoints.back() - end).norm() > tol_ || out.waypoints.size() == 1) out.waypoints.push_back(end);
    else out.waypoints.back() = end;
    out.segments = std::move(merged);
    path_ = std::move(out);
    return true;
  }

  const Vec2 start_;
  const double heading_;
  const Vec2 target_;
  const Rect field_;
  SegmentExposureCache& cache_;
  const ThreatGrid& grid_;
  const CurvatureSearchOptions& o_;
  const double R_;
  const std::optional<TangentGoal> goal_;
  const bool timed_ = o_.min_length > 0.0 || std::isfinite(o_.max_length);
  Vec2 end_ = Vec2::Zero();  // where the path found ends (the tangent point, with a goal circle)
  double scale_ = 1.0, tol_ = 0.0, margin_ = 0.0, wl_ = 1.0, step_ = 0.0;
  Rect region_;
  std::vector<Node> nodes_;
  std::unordered_map<std::int32_t, std::vector<PathSegment>> links_;  // the stored links of kLink nodes
  std::vector<PathSegment> one_{PathSegment{}};
  std::size_t expansions_ = 0;
  FlownPath path_;
  std::optional<SegmentExposureCache> ranking_;
};

bool finite_rect(const Rect& r) {
  return std::isfinite(r.x_min) && std::isfinite(r.x_max) && std::isfinite(r.y_min) && std::isfinite(r.y_max);
}

}  // namespace

bool CurvatureSearchOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string m) {
    if (why != nullptr) *why = std::move(m);
    return false;
  };
  if (!(radius > 0.0) || !std::isfinite(radius)) return fail(fmt::format("radius = {} m must be positive and finite", radius));
  if (!(clearance_margin >= 0.0) || !std::isfinite(clearance_margin))
    return fail(fmt::format("clearance_margin = {} m must be finite and non-negative", clearance_margin));
  if (!(cell >= 0.0) || !std::isfinite(cell)) return fail(fmt::format("cell = {} m must be finite and non-negative (0: automatic)", cell));
  if (headings < 4 || headings > 4096) return fail(fmt::format("headings = {} must be in [4, 4096]", headings));
  if (refinements < 0 || refinements > 16) return fail(fmt::format("refinements = {} must be in [0, 16]", refinements));
  if (!(w_L >= 0.0) || !std::isfinite(w_L)) return fail(fmt::format("w_L = {} must be finite and non-negative", w_L));
  if (!(w_T >= 0.0) || !std::isfinite(w_T)) return fail(fmt::format("w_T = {} must be finite and non-negative", w_T));
  if (!(capture_radius >= 0.0) || !std::isfinite(capture_radius))
    return fail(fmt::format("capture_radius = {} m must be finite and non-negative", capture_radius));
  if (!(ranking_tail_tol >= 0.0 && ranking_tail_tol < 1.0))
    return fail(fmt::format("ranking_tail_tol = {} must be in [0, 1)", ranking_tail_tol));
  if (!(min_length >= 0.0) || !std::isfinite(min_length) || !(max_length > min_length))
    return fail(fmt::format("min_length = {} m and max_length = {} m must satisfy 0 <= min_length < max_length", min_length, max_length));
  if (max_lattice_states < 1000) return fail(fmt::format("max_lattice_states = {} must be at least 1000", max_lattice_states));
  return true;
}

std::string CurvatureSearchReport::resolution() const {
  return fmt::format("cells of {:.4g} m, {} headings, turn radius {:.4g} m", cell, headings, radius);
}

namespace {

CurvatureSearchResult run_search(const Vec2& start, double start_heading, const Vec2& target,
                                 const std::optional<TangentGoal>& goal, const Rect& field,
                                 SegmentExposureCache& cache, const CurvatureSearchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("search_curvature_bounded_path: " + why);
  if (!start.allFinite() || !target.allFinite() || !std::isfinite(start_heading))
    throw std::invalid_argument("search_curvature_bounded_path: the start, its heading and the target must be finite");
  if (!finite_rect(field) || !(field.x_max > field.x_min) || !(field.y_max > field.y_min))
    throw std::invalid_argument(fmt::format("search_curvature_bounded_path: the field [{}, {}] x [{}, {}] must be finite and not empty",
                                            field.x_min, field.x_max, field.y_min, field.y_max));

  CurvatureSearchResult result;
  CurvatureSearchReport& rep = result.report;
  rep.headings = options.headings;
  rep.radius = options.radius;
  if (goal && (!goal->centre.allFinite() || !(goal->radius >= options.radius) || !std::isfinite(goal->radius) ||
               (goal->side != 1.0 && goal->side != -1.0)))
    throw std::invalid_argument(fmt::format("search_curvature_bounded_path_to_circle: the circle (centre finite, radius {} >= "
                                            "the turn radius {}, side +1 or -1, not {}) is not one it can join",
                                            goal->radius, options.radius, goal->side));
  Search search(start, start_heading, target, field, cache, options, goal);
  auto finish = [&](std::string message) {
    rep.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rep.expansions = search.expansions();
    if (rep.found) {
      result.path = search.take_path();
      result.path.message = fmt::format("from the curvature-bounded search ({}, {} expansions)", rep.resolution(), rep.expansions);
    } else {
      result.path.message = std::move(message);
    }
    return result;
  };

  // Where no path can exist at any resolution, the claim is exact.
  const double tol = 1e-9 * std::max({1.0, start.cwiseAbs().maxCoeff(), target.cwiseAbs().maxCoeff()});
  if (!goal && !((target - start).norm() > 0.0)) return finish("the start is the target");
  if (options.keep_in_field && (!field.contains(start, tol) || (!goal && !field.contains(target, tol)))) {
    rep.exhausted = true;
    return finish("the start or the target lies outside the field");
  }
  for (const auto& [p, name] : {std::pair<Vec2, const char*>{start, "start"}, {target, "target"}}) {
    if (goal && p == target) continue;
    if (!(search.point_clearance(p) >= options.clearance_margin)) {
      rep.exhausted = true;
      return finish(fmt::format("the {} lies within a lethal radius (plus the margin)", name));
    }
  }

  // The resolutions: the first cell, then halves while the lattice is exhausted; the
  // expansion budget (over all of them) bounds the time a fine lattice may take.
  std::vector<double> cells{options.cell > 0.0 ? options.cell : search.automatic_cell()};
  for (int r = 0; r < options.refinements; ++r) cells.push_back(0.5 * cells.back());
  const std::size_t budget = options.max_expansions > 0 ? options.max_expansions : kAutomaticExpansions;

  rep.cell = cells.front();
  if (search.try_start_shot()) {
    rep.found = true;
    return finish("");
  }
  // The first lattice, then (exhausted) the same lattice seeded with the start's links, then
  // the finer ones: the seeded run costs about as much as the first, a refinement four times
  // more (one window of seed 9059 of the completeness tests: 5,200 expansions seeded, 358,000
  // through two refinements).
  for (size_t r = 0; r <= cells.size(); ++r) {
    const bool seeded = r == 1;
    const double c = cells[r <= 1 ? 0 : r - 1];
    rep.cell = std::min(rep.cell, c);
    ++rep.searches;
    const Outcome out = search.run(c, budget, seeded);
    if (out == Outcome::Found) {
      rep.found = true;
      return finish("");
    }
    if (out == Outcome::Exhausted) rep.exhausted_cell = c;
    if (out == Outcome::OverBudget) {
      std::string coarser = rep.exhausted_cell > 0.0
                                ? fmt::format("; the lattice of cells of {:.4g} m was exhausted without one", rep.exhausted_cell)
                                : std::string();
      return finish(fmt::format("the curvature-bounded search stopped after {} expansions ({}) without a path{}",
                                search.expansions(), rep.resolution(), coarser));
    }
  }
  rep.exhausted = true;
  return finish(fmt::format("no curvature-bounded path: every reachable lattice state was expanded ({})", rep.resolution()));
}

}  // namespace

CurvatureSearchResult search_curvature_bounded_path(const Vec2& start, double start_heading, const Vec2& target,
                                                    const Rect& field, SegmentExposureCache& cache,
                                                    const CurvatureSearchOptions& options) {
  return run_search(start, start_heading, target, std::nullopt, field, cache, options);
}

CurvatureSearchResult search_curvature_bounded_path_to_circle(const Vec2& start, double start_heading,
                                                              const TangentGoal& goal, const Vec2& target,
                                                              const Rect& field, SegmentExposureCache& cache,
                                                              const CurvatureSearchOptions& options) {
  return run_search(start, start_heading, target, goal, field, cache, options);
}

}  // namespace cti
