#pragma once
// The statistics of the report's tables and charts.
#include <cstddef>
#include <vector>

#include "experiments/runner/experiment.hpp"

namespace cti {

// A group statistic: mean and standard deviation (lo/hi = mean -/+ std) or median and
// interquartile range (lo/hi = first/third quartile).
struct GroupStat {
  size_t n = 0;
  double center = 0.0, lo = 0.0, hi = 0.0, spread = 0.0;  // spread: std, or q3 - q1
  double min = 0.0, max = 0.0;
};
// Non-finite values are ignored; n = 0 when none is left.
GroupStat group_stat(const std::vector<double>& values, Statistic s);

// Least-squares slope of log(y) against log(x) over the points with x > 0 and y > 0; NaN with
// fewer than two distinct x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace cti
