#pragma once
// Exposure (and loop clearance) of flown-path segments against one threat list, remembered by
// exact geometry.
// The candidates of a vehicle (and of vehicles with the same turn radius) share most of their
// corners and lines bit for bit, so one plan computes each distinct segment once. The value
// for a key is a deterministic function of it, so a hit returns exactly what a miss computes.
// Safe to share between threads.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "core/model/scenario.hpp"
#include "core/threats/far_field.hpp"
#include "core/threats/threat_grid.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {

class SegmentExposureCache {
 public:
  // The threat list must outlive the cache. rel_tol is the arcs' quadrature tolerance,
  // tail_tol the share of a value that far threats may be left out for (0: none).
  SegmentExposureCache(const std::vector<Threat>& threats, double floor, double rel_tol,
                       double tail_tol = 0.0);

  const std::vector<Threat>& threats() const { return *threats_; }
  const ThreatGrid& grid() const { return grid_; }
  double floor() const { return floor_; }
  double rel_tol() const { return rel_tol_; }
  double tail_tol() const { return tail_tol_; }
  // True when this cache computes what (threats, floor, rel_tol, tail_tol) asks for.
  bool serves(const std::vector<Threat>& threats, double floor, double rel_tol,
              double tail_tol) const;

  double segment(const PathSegment& segment);
  // The segment's nearest threat (nearest_threat in flown_path.hpp): the candidates of a
  // vehicle share most of their segments, so their clearances recur as their exposures do.
  ThreatGrid::Nearest segment_clearance(const PathSegment& segment);
  // One full turn of the circle.
  double circle(const Vec2& centre, double radius);
  // The circle's clearance: the least distance from it to a threat minus that threat's lethal
  // radius (ThreatGrid::nearest). Loiter-loop sites recur across a vehicle's candidates,
  // which share their lines.
  double circle_clearance(const Vec2& centre, double radius);
  // The least exposed loiter-loop site on one line (best_loiter_loop), remembered by the line,
  // the loop radius, the clearance margin, the keep-away circle and the field.
  using LineKey = std::array<double, 13>;
  std::optional<LoiterLoop> loop_site(const LineKey& key,
                                      const std::function<std::optional<LoiterLoop>()>& compute);

  std::size_t hits() const;
  std::size_t misses() const;

 private:
  using Key = std::array<double, 5>;
  struct KeyHash {
    template <std::size_t N>
    std::size_t operator()(const std::array<double, N>& k) const;
  };
  template <class Compute>
  double lookup(const Key& key, Compute&& compute);

  const std::vector<Threat>* threats_;
  double floor_, rel_tol_, tail_tol_;
  ThreatGrid grid_;
  std::shared_ptr<const FarField> far_;  // lines on large fields (ThreatField's rule); null if not
  mutable std::mutex mutex_;
  std::unordered_map<Key, double, KeyHash> values_;
  std::unordered_map<Key, ThreatGrid::Nearest, KeyHash> clearances_;
  std::unordered_map<LineKey, std::optional<LoiterLoop>, KeyHash> loop_sites_;
  std::size_t hits_ = 0, misses_ = 0;
};

}  // namespace cti
