#include "core/trajectory/path_jog.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cti {

std::vector<Vec2> insert_jog(const std::vector<Vec2>& wp, int seg, double side, double extra) {
  if (extra <= 0.0 || seg < 0 || seg + 1 >= static_cast<int>(wp.size())) return wp;
  const Vec2 a = wp[seg], b = wp[seg + 1];
  const double Ls = (b - a).norm();
  const double half = 0.5 * (Ls + extra);
  const double h = std::sqrt(std::max(0.0, half * half - 0.25 * Ls * Ls));
  const Vec2 n = Vec2(-(b - a).y(), (b - a).x()) / Ls;
  std::vector<Vec2> out = wp;
  out.insert(out.begin() + seg + 1, 0.5 * (a + b) + side * h * n);
  return out;
}

JogChoice best_jog(const std::vector<Vec2>& wp, double extra, const Rect& field,
                   const ThreatField& threats, const ExposureOptions& opts) {
  JogChoice best;
  best.exposure = std::numeric_limits<double>::infinity();
  const int nseg = static_cast<int>(wp.size()) - 1;
  for (int s = (nseg > 1 ? 1 : 0); s < nseg; ++s) {
    if ((wp[s + 1] - wp[s]).norm() <= 0.0) continue;
    for (double side : {1.0, -1.0}) {
      const std::vector<Vec2> j = insert_jog(wp, s, side, extra);
      if (!field.contains(j[s + 1])) continue;
      const double e = polyline_exposure(threats, j, opts);
      if (e < best.exposure) best = {s, side, e};
    }
  }
  return best;
}

}  // namespace cti
