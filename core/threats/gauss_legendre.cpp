#include "core/threats/gauss_legendre.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cti {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void gauss_legendre_unit(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  if (n < 1)
    throw std::invalid_argument("gauss_legendre_unit: n = " + std::to_string(n) + " must be >= 1");
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  // Newton on the Legendre polynomial P_n from the usual cosine guesses; symmetric pairs.
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int j = 1; j <= n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
      }
      dp = n * (z * p1 - p2) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    const double w = 2.0 / ((1.0 - z * z) * dp * dp);
    // On [0, 1]: t = (1 + x) / 2, weight halved.
    nodes[i] = 0.5 * (1.0 - z);
    nodes[n - 1 - i] = 0.5 * (1.0 + z);
    weights[i] = weights[n - 1 - i] = 0.5 * w;
  }
}

}  // namespace cti
