#include "core/threats/threat_grid.hpp"

namespace cti {

ThreatGrid::ThreatGrid(const std::vector<Threat>& threats) : threats_(&threats) {
  if (threats.empty()) return;
  Vec2 lo = threats.front().position, hi = lo;
  for (const Threat& t : threats) {
    lo = lo.cwiseMin(t.position);
    hi = hi.cwiseMax(t.position);
    max_lethal_ = std::max(max_lethal_, t.lethal_radius);
  }
  const Vec2 span = hi - lo;
  // About two threats per cell; a degenerate (collinear or single) set gets a square cell.
  const double area = std::max(span.x(), 1e-9) * std::max(span.y(), 1e-9);
  cell_ = std::sqrt(2.0 * area / static_cast<double>(threats.size()));
  cell_ = std::max({cell_, 1e-6 * std::max(span.x(), span.y()), 1e-12});
  const double max_cells = 4.0 * static_cast<double>(threats.size()) + 16.0;
  while ((std::floor(span.x() / cell_) + 1.0) * (std::floor(span.y() / cell_) + 1.0) > max_cells) cell_ *= 2.0;
  origin_ = lo;
  nx_ = static_cast<int>(std::floor(span.x() / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(span.y() / cell_)) + 1;
  std::vector<int> cell_of(threats.size());
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (size_t k = 0; k < threats.size(); ++k) {
    cell_of[k] = cell_y(threats[k].position.y()) * nx_ + cell_x(threats[k].position.x());
    ++start_[cell_of[k] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(threats.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t k = 0; k < threats.size(); ++k) order_[fill[cell_of[k]]++] = static_cast<int>(k);
  px_.resize(order_.size());
  py_.resize(order_.size());
  strength_.resize(order_.size());
  for (size_t k = 0; k < order_.size(); ++k) {
    const Threat& t = threats[order_[k]];
    px_[k] = t.position.x(), py_[k] = t.position.y(), strength_[k] = t.strength;
  }
  strength_sat_.assign(static_cast<size_t>(nx_ + 1) * (ny_ + 1), 0.0);
  for (int j = 0; j < ny_; ++j) {
    double row = 0.0;
    for (int i = 0; i < nx_; ++i) {
      const int c = j * nx_ + i;
      for (int k = start_[c]; k < start_[c + 1]; ++k) row += strength_[k];
      strength_sat_[static_cast<size_t>(j + 1) * (nx_ + 1) + i + 1] = strength_before(i + 1, j) + row;
    }
  }
}

double ThreatGrid::box_strength(int i0, int i1, int j0, int j1) const {
  return strength_before(i1 + 1, j1 + 1) - strength_before(i0, j1 + 1) - strength_before(i1 + 1, j0) +
         strength_before(i0, j0);
}

int ThreatGrid::cell_x(double x) const {
  const double i = std::floor((x - origin_.x()) / cell_);
  if (!(i > 0.0)) return 0;  // NaN included: a cast of NaN to int is undefined
  return static_cast<int>(std::min(i, static_cast<double>(nx_ - 1)));
}

int ThreatGrid::cell_y(double y) const {
  const double j = std::floor((y - origin_.y()) / cell_);
  if (!(j > 0.0)) return 0;
  return static_cast<int>(std::min(j, static_cast<double>(ny_ - 1)));
}

}  // namespace cti
