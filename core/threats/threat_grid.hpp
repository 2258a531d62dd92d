#pragma once
// A uniform bucket grid over the threats, for exact nearest-threat queries against a segment
// without visiting every threat: cells are visited in rings around the segment's bounding box
// and the search stops once no unvisited threat can be nearer (every threat of ring r + 1 or
// beyond is at least r cell widths from the box, so at least that from the segment).
// The same rings serve sums over threats that fall off with distance (exposure, intensity):
// near rings first, stopping once what the rest can add is certified negligible.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"

namespace cti {

class ThreatGrid {
 public:
  explicit ThreatGrid(const std::vector<Threat>& threats);

  const std::vector<Threat>& threats() const { return *threats_; }

  // The threat that minimises distance(threat) - lethal_radius, where `distance` is the exact
  // distance from a threat's position to a segment lying inside the box [lo, hi]; with its
  // value. index -1 (value +inf) when there are no threats.
  struct Nearest {
    int index = -1;
    double value = std::numeric_limits<double>::infinity();
  };
  template <class Distance>
  Nearest nearest(const Vec2& lo, const Vec2& hi, Distance&& distance) const;
  // The same for a point: the threat whose lethal radius is nearest to p, and p's clearance
  // from it (negative inside the radius).
  Nearest nearest_to_point(const Vec2& p) const {
    return nearest(p, p, [&](const Vec2& q) { return (q - p).norm(); });
  }

  // Calls f(j) for every threat j whose centre may lie in the box [lo, hi] (a superset).
  template <class F>
  void for_each_in(const Vec2& lo, const Vec2& hi, F&& f) const;

  // The sum over threats of share(position, strength) >= 0 for a query (a point, a segment,
  // an arc) inside the box [lo, hi], taken ring by ring outwards. After a ring it stops when
  // the threats not yet visited are certified to add at most rel_tol of the sum so far: each
  // of them lies at least (r - 1) cell widths from the box if it is in ring r, and
  // `per_strength(d)` bounds the share of a unit-strength threat at least d from every point
  // of the query (non-increasing in d). So value <= exact <= value + tail_bound and
  // tail_bound <= rel_tol * value. rel_tol = 0 visits every threat. The order of summation
  // depends only on the box and the threats, never on threads.
  struct Sum {
    double value = 0.0;
    double tail_bound = 0.0;  // what the threats left out can add at most
    int visited = 0;
  };
  template <class Share, class PerStrength>
  Sum sum_nearest_first(const Vec2& lo, const Vec2& hi, double rel_tol, Share&& share,
                        PerStrength&& per_strength) const;
  // The same, with `whole()` the sum over every threat computed the caller's faster way: used
  // instead of the rings when no threat can be left out (rel_tol = 0, or the rings would have
  // to cover most of them anyway), the shares summed so far dropped. So `share` must have no
  // side effects here; the form above visits each threat at most once.
  template <class Share, class PerStrength, class Whole>
  Sum sum_nearest_first(const Vec2& lo, const Vec2& hi, double rel_tol, Share&& share,
                        PerStrength&& per_strength, Whole&& whole) const;

  int size() const { return static_cast<int>(order_.size()); }

 private:
  // The ring walk of sum_nearest_first; when the rings would cover most threats anyway it
  // returns finish(sum so far, the clipped box of cells visited: i0, i1, j0, j1).
  template <class Share, class PerStrength, class Finish>
  Sum walk_rings(const Vec2& lo, const Vec2& hi, double rel_tol, Share&& share,
                 PerStrength&& per_strength, Finish&& finish) const;
  // Adds share() of every threat outside the cells [i0, i1] x [j0, j1] to `sum`, row by row.
  template <class Share>
  void add_outside(Sum& sum, int i0, int i1, int j0, int j1, Share&& share) const;

 public:

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  const std::vector<Threat>* threats_;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  double max_lethal_ = 0.0;
  // Summed strength of the cells [0, i) x [0, j), (nx + 1) x (ny + 1).
  double strength_before(int i, int j) const { return strength_sat_[static_cast<size_t>(j) * (nx_ + 1) + i]; }
  double box_strength(int i0, int i1, int j0, int j1) const;

  std::vector<int> start_;  // CSR: threats of cell c are order_[start_[c] .. start_[c + 1])
  std::vector<int> order_;
  // Position and strength in CSR order, for the sums (contiguous per row of cells).
  std::vector<double> px_, py_, strength_;
  std::vector<double> strength_sat_;
};

template <class Distance>
ThreatGrid::Nearest ThreatGrid::nearest(const Vec2& lo, const Vec2& hi, Distance&& distance) const {
  Nearest best;
  if (order_.empty()) return best;
  const int i0 = cell_x(lo.x()), i1 = cell_x(hi.x()), j0 = cell_y(lo.y()), j1 = cell_y(hi.y());
  auto visit = [&](int i, int j) {
    const int c = j * nx_ + i;
    for (int k = start_[c]; k < start_[c + 1]; ++k) {
      const Threat& t = (*threats_)[order_[k]];
      const double v = distance(t.position) - t.lethal_radius;
      if (v < best.value || (v == best.value && order_[k] < best.index)) best.value = v, best.index = order_[k];
    }
  };
  const int rings = std::max({i0, nx_ - 1 - i1, j0, ny_ - 1 - j1, 0});
  for (int r = 0; r <= rings; ++r) {
    // Ring 0 is the index box itself; ring r > 0 the cells at Chebyshev distance r from it,
    // clipped to the grid.
    const int a0 = i0 - r, a1 = i1 + r, b0 = j0 - r, b1 = j1 + r;
    for (int j = std::max(b0, 0); j <= std::min(b1, ny_ - 1); ++j) {
      if (r == 0 || j == b0 || j == b1) {
        for (int i = std::max(a0, 0); i <= std::min(a1, nx_ - 1); ++i) visit(i, j);
      } else {
        if (a0 >= 0) visit(a0, j);
        if (a1 <= nx_ - 1 && a1 != a0) visit(a1, j);
      }
    }
    // Every threat not yet visited lies at least r cells from the box.
    if (best.value < r * cell_ - max_lethal_) break;
  }
  return best;
}

template <class F>
void ThreatGrid::for_each_in(const Vec2& lo, const Vec2& hi, F&& f) const {
  if (order_.empty()) return;
  const int i0 = cell_x(lo.x()), i1 = cell_x(hi.x()), j0 = cell_y(lo.y()), j1 = cell_y(hi.y());
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * nx_ + i;
      for (int k = start_[c]; k < start_[c + 1]; ++k) f(order_[k]);
    }
}

template <class Share>
void ThreatGrid::add_outside(Sum& sum, int i0, int i1, int j0, int j1, Share&& share) const {
  auto range = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k) sum.value += share(Vec2(px_[k], py_[k]), strength_[k]);
    sum.visited += k1 - k0;
  };
  range(0, start_[j0 * nx_]);
  for (int j = j0; j <= j1; ++j) {
    range(start_[j * nx_], start_[j * nx_ + i0]);
    range(start_[j * nx_ + i1 + 1], start_[(j + 1) * nx_]);
  }
  range(start_[(j1 + 1) * nx_], size());
}

template <class Share, class PerStrength>
ThreatGrid::Sum ThreatGrid::sum_nearest_first(const Vec2& lo, const Vec2& hi, double rel_tol,
                                              Share&& share, PerStrength&& per_strength) const {
  if (order_.empty()) return Sum{};
  // The rest goes in row by row, each threat once (shares may keep state, e.g. threats
  // set aside for quadrature).
  if (!(rel_tol > 0.0)) {
    Sum all;
    add_outside(all, 0, -1, 0, -1, share);
    return all;
  }
  return walk_rings(lo, hi, rel_tol, share, per_strength, [&](Sum sum, int i0, int i1, int j0, int j1) {
    add_outside(sum, i0, i1, j0, j1, share);
    return sum;
  });
}

template <class Share, class PerStrength, class Whole>
ThreatGrid::Sum ThreatGrid::sum_nearest_first(const Vec2& lo, const Vec2& hi, double rel_tol,
                                              Share&& share, PerStrength&& per_strength,
                                              Whole&& whole) const {
  if (order_.empty()) return Sum{};
  auto everything = [&] {
    Sum all;
    all.value = whole();
    all.visited = size();
    return all;
  };
  if (!(rel_tol > 0.0)) return everything();
  return walk_rings(lo, hi, rel_tol, share, per_strength, [&](const Sum&, int, int, int, int) { return everything(); });
}

template <class Share, class PerStrength, class Finish>
ThreatGrid::Sum ThreatGrid::walk_rings(const Vec2& lo, const Vec2& hi, double rel_tol, Share&& share,
                                       PerStrength&& per_strength, Finish&& finish) const {
  Sum sum;
  const int i0 = cell_x(lo.x()), i1 = cell_x(hi.x()), j0 = cell_y(lo.y()), j1 = cell_y(hi.y());
  const int rings = std::max({i0, nx_ - 1 - i1, j0, ny_ - 1 - j1, 0});
  // tail[r]: the bound on every threat beyond ring r, sum over rings q > r of (strength in
  // ring q) * per_strength((q - 1) cells).
  // Per thread, so that a sum allocates nothing once warm.
  thread_local std::vector<double> tail;
  if (rel_tol > 0.0) {
    tail.assign(static_cast<size_t>(rings) + 1, 0.0);
    auto inside = [&](int r) {
      return box_strength(std::max(i0 - r, 0), std::min(i1 + r, nx_ - 1), std::max(j0 - r, 0),
                          std::min(j1 + r, ny_ - 1));
    };
    double outer = inside(rings);
    for (int r = rings - 1; r >= 0; --r) {
      const double in = inside(r);
      tail[r] = tail[r + 1] + std::max(outer - in, 0.0) * per_strength(r * cell_);
      outer = in;
    }
  }
  auto range = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k) sum.value += share(Vec2(px_[k], py_[k]), strength_[k]);
    sum.visited += k1 - k0;
  };
  auto row = [&](int j, int a, int b) { range(start_[j * nx_ + a], start_[j * nx_ + b + 1]); };
  for (int r = 0; r <= rings; ++r) {
    const int a0 = i0 - r, a1 = i1 + r, b0 = j0 - r, b1 = j1 + r;
    const int ca0 = std::max(a0, 0), ca1 = std::min(a1, nx_ - 1);
    for (int j = std::max(b0, 0); j <= std::min(b1, ny_ - 1); ++j) {
      if (r == 0 || j == b0 || j == b1) {
        row(j, ca0, ca1);
      } else {
        if (a0 >= 0) row(j, a0, a0);
        if (a1 <= nx_ - 1 && a1 != a0) row(j, a1, a1);
      }
    }
    if (r < rings && tail[r] <= rel_tol * sum.value) {
      sum.tail_bound = tail[r];
      break;
    }
    // The sum so far bounds the stopping ring from above (the sum only grows). At rings 1, 2,
    // 4, 8, ... when that ring's box would hold more than a third of the threats, the rest is
    // summed without the rings (finish): a threat costs about three times as much ring by
    // ring as in whole rows.
    if (r >= 1 && (r & (r - 1)) == 0) {
      int stop = r;
      while (stop < rings && tail[stop] > rel_tol * sum.value) ++stop;
      const int sa0 = std::max(i0 - stop, 0), sa1 = std::min(i1 + stop, nx_ - 1);
      long inside = 0;
      for (int j = std::max(j0 - stop, 0); j <= std::min(j1 + stop, ny_ - 1); ++j)
        inside += start_[j * nx_ + sa1 + 1] - start_[j * nx_ + sa0];
      if (3 * inside > size()) {
        return finish(sum, std::max(i0 - r, 0), std::min(i1 + r, nx_ - 1), std::max(j0 - r, 0),
                      std::min(j1 + r, ny_ - 1));
      }
    }
  }
  return sum;
}

}  // namespace cti
