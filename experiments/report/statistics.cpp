#include "experiments/report/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace cti {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * (sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
}

}  // namespace

GroupStat group_stat(const std::vector<double>& values, Statistic s) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  GroupStat g;
  g.n = v.size();
  if (v.empty()) {
    g.center = g.lo = g.hi = g.spread = g.min = g.max = kNaN;
    return g;
  }
  std::sort(v.begin(), v.end());
  g.min = v.front(), g.max = v.back();
  if (s == Statistic::MeanStd) {
    double sum = 0.0;
    for (double x : v) sum += x;
    g.center = sum / v.size();
    double ss = 0.0;
    for (double x : v) ss += (x - g.center) * (x - g.center);
    g.spread = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
    g.lo = g.center - g.spread, g.hi = g.center + g.spread;
  } else {
    g.center = quantile(v, 0.5);
    g.lo = quantile(v, 0.25), g.hi = quantile(v, 0.75);
    g.spread = g.hi - g.lo;
  }
  return g;
}

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(y[i]))
      lx.push_back(std::log(x[i])), ly.push_back(std::log(y[i]));
  if (std::set<double>(lx.begin(), lx.end()).size() < 2) return kNaN;
  const double n = lx.size();
  double mx = 0, my = 0;
  for (size_t i = 0; i < lx.size(); ++i) mx += lx[i] / n, my += ly[i] / n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < lx.size(); ++i) sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
  return sxy / sxx;
}

}  // namespace cti
