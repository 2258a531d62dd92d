#pragma once
// The Gauss-Legendre quadrature rule, shared by the exposure integral and the joint
// trajectory NLP's fixed-point exposure.
#include <vector>

namespace cti {

// Nodes (ascending) and weights of the n-point Gauss-Legendre rule on [0, 1] (weights sum to
// 1); exact for polynomials of degree up to 2n - 1. Throws std::invalid_argument for n < 1.
void gauss_legendre_unit(int n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace cti
