#include "core/trajectory/segment_exposure_cache.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/threats/arc_exposure.hpp"
#include "core/threats/exposure.hpp"
#include "core/trajectory/flown_path.hpp"

namespace cti {

SegmentExposureCache::SegmentExposureCache(const std::vector<Threat>& threats, double floor,
                                           double rel_tol, double tail_tol)
    : threats_(&threats), floor_(floor), rel_tol_(rel_tol), tail_tol_(tail_tol), grid_(threats) {
  if (tail_tol > 0.0 && static_cast<int>(threats.size()) >= ThreatField::far_field_min_threats()) {
    far_ = FarField::shared(threats, floor, tail_tol);
  }
}

bool SegmentExposureCache::serves(const std::vector<Threat>& threats, double floor,
                                  double rel_tol, double tail_tol) const {
  return &threats == threats_ && floor == floor_ && rel_tol == rel_tol_ && tail_tol == tail_tol_;
}

template <std::size_t N>
std::size_t SegmentExposureCache::KeyHash::operator()(const std::array<double, N>& k) const {
  std::size_t h = 1469598103934665603ULL;
  for (double v : k) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    h ^= bits + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  }
  return h;
}

template <class Compute>
double SegmentExposureCache::lookup(const Key& key, Compute&& compute) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = values_.find(key);
    if (it != values_.end()) {
      ++hits_;
      return it->second;
    }
  }
  // Computed outside the lock; two threads racing on one key compute the same value.
  const double value = compute();
  std::lock_guard<std::mutex> lock(mutex_);
  ++misses_;
  values_.emplace(key, value);
  return value;
}

namespace {
// The fifth entry tells lines (-inf) from arcs (their sweep); a circle has +inf for its start
// angle.
std::array<double, 5> segment_key(const PathSegment& seg) {
  if (const auto* l = std::get_if<LineSegment>(&seg))
    return {l->p0.x(), l->p0.y(), l->p1.x(), l->p1.y(), -std::numeric_limits<double>::infinity()};
  const ArcSegment& a = std::get<ArcSegment>(seg);
  return {a.centre.x(), a.centre.y(), a.radius, a.start_angle, a.sweep};
}
}  // namespace

double SegmentExposureCache::segment(const PathSegment& seg) {
  return lookup(segment_key(seg), [&] {
    // Through the far field first, when it applies and its certified gap is within the
    // tolerance; else nearest first.
    if (far_) {
      FarField::Value v;
      bool ok;
      if (const auto* l = std::get_if<LineSegment>(&seg)) ok = far_->segment(l->p0, l->p1, v);
      else {
        const ArcSegment& a = std::get<ArcSegment>(seg);
        ok = far_->arc(a.centre, a.radius, a.start_angle, a.sweep, rel_tol_, v);
      }
      if (ok && v.gap <= tail_tol_ * v.value) return v.value;
    }
    return path_segment_exposure(grid_, seg, floor_, rel_tol_, tail_tol_);
  });
}

ThreatGrid::Nearest SegmentExposureCache::segment_clearance(const PathSegment& seg) {
  const Key key = segment_key(seg);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = clearances_.find(key);
    if (it != clearances_.end()) {
      ++hits_;
      return it->second;
    }
  }
  const ThreatGrid::Nearest n = nearest_threat(grid_, seg);  // outside the lock, as in lookup
  std::lock_guard<std::mutex> lock(mutex_);
  ++misses_;
  clearances_.emplace(key, n);
  return n;
}

double SegmentExposureCache::circle(const Vec2& centre, double radius) {
  const Key key{centre.x(), centre.y(), radius, std::numeric_limits<double>::infinity(), 2.0 * M_PI};
  return lookup(key, [&] {
    FarField::Value v;
    if (far_ && far_->arc(centre, radius, 0.0, 2.0 * M_PI, rel_tol_, v) && v.gap <= tail_tol_ * v.value) return v.value;
    return circle_exposure(grid_, centre, radius, floor_, rel_tol_, tail_tol_);
  });
}

double SegmentExposureCache::circle_clearance(const Vec2& centre, double radius) {
  const Key key{centre.x(), centre.y(), radius, std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity()};
  return lookup(key, [&] {
    const Vec2 box = Vec2::Constant(radius);
    return grid_.nearest(centre - box, centre + box, [&](const Vec2& p) { return std::abs((p - centre).norm() - radius); }).value;
  });
}

std::optional<LoiterLoop> SegmentExposureCache::loop_site(
    const LineKey& key, const std::function<std::optional<LoiterLoop>()>& compute) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = loop_sites_.find(key);
    if (it != loop_sites_.end()) {
      ++hits_;
      return it->second;
    }
  }
  std::optional<LoiterLoop> site = compute();  // outside the lock, as in lookup
  std::lock_guard<std::mutex> lock(mutex_);
  ++misses_;
  return loop_sites_.emplace(key, std::move(site)).first->second;
}

std::size_t SegmentExposureCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

std::size_t SegmentExposureCache::misses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return misses_;
}

}  // namespace cti
