#pragma once
// A uniform bucket grid over the threats, for exact nearest-threat queries against a segment
// without visiting every threat: cells are visited in rings around the segment's bounding box
// and the search stops once no unvisited threat can be nearer (every threat of ring r + 1 or
// beyond is at least r cell widths from the box, so at least that from the segment).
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

  // Calls f(j) for every threat j whose centre may lie in the box [lo, hi] (a superset).
  template <class F>
  void for_each_in(const Vec2& lo, const Vec2& hi, F&& f) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  const std::vector<Threat>* threats_;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  double max_lethal_ = 0.0;
  std::vector<int> start_;  // CSR: threats of cell c are order_[start_[c] .. start_[c + 1])
  std::vector<int> order_;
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

}  // namespace cti
