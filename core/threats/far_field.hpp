#pragma once
// The intensity sum_j s_j / max(d_j, floor)^4 at a point without visiting every threat: the
// threats of the cells near the point's cell are summed exactly, the rest through a local
// expansion per cell (precomputed for every cell at once by FFT convolution), and a certified
// bound on what the expansion can be wrong by, so that
//     value <= exact <= value + gap.
// The bound is proven in far_field.cpp. Building costs O(C log C) for C cells (about two threats
// per cell; 0.45 s and ~40 arrays of 4 C complex numbers, transient, at 100,000 threats) and a
// query O(near threats + order^2); the near zone is (2 near_cells + 1)^2 cells. At the
// defaults the gap is within 1e-4 of the value at about 99.9 % of the points of a uniform
// field (bench_exposure's BM_IntensityFarField); where it is not, callers fall back.
#include <complex>
#include <memory>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"

namespace cti {

class FarField {
 public:
  struct Options {
    int order = 6;       // degree of the local expansion in the query's offset from its cell
    int near_cells = 5;  // cells at Chebyshev distance <= this from the query's cell: exact
    double threats_per_cell = 2.0;
  };
  FarField() = default;
  FarField(const std::vector<Threat>& threats, double distance_floor);
  FarField(const std::vector<Threat>& threats, double distance_floor, const Options& options);
  // The options whose gap certifies `tail_tol` at nearly every point of a uniform field: order
  // 6 for 1e-4 (the default tolerance), 10 for 1e-6, 14 for 1e-8 (the truncation falls as
  // (sqrt 2 / (near_cells + 1))^order); false below 5e-9, where no order pays.
  static bool options_for(double tail_tol, Options& out);
  // The far field of these threats for `tail_tol` (options_for), shared: the road graph's
  // threat field and the trajectories' exposure cache of one plan ask for the same one, and
  // building it is the costly part. Holds the last one built while anybody uses it (compared by
  // content, so equal threat lists share). Null where options_for is false or the field is not
  // usable. Safe to call from several threads.
  static std::shared_ptr<const FarField> shared(const std::vector<Threat>& threats, double distance_floor,
                                                double tail_tol);

  // False when the expansion does not apply: no threats, the point outside the grid, or a
  // distance floor larger than the near zone (the far kernel would not be 1 / d^4).
  struct Value {
    double value = 0.0;  // a lower bound of the exact intensity
    double gap = 0.0;    // exact - value lies in [0, gap]
    int visited = 0;     // threats summed exactly
  };
  bool intensity(const Vec2& p, Value& out) const;
  // The same for the exposure integral_a^b intensity ds of the straight segment a -> b: the
  // segment is cut where it crosses cell edges; on each piece the near threats are integrated
  // in closed form (line_exposure_kernel) and the local expansion exactly as a polynomial, and
  // the piece's share of the gap is its length times twice its cell's bound. False when either
  // end is outside the grid (or the far field is not usable).
  bool segment(const Vec2& a, const Vec2& b, Value& out) const;
  // The same for the circular arc centre + r (cos u, sin u), u from start_angle over sweep
  // (|sweep| <= 2 pi; a full circle is sweep 2 pi): the near threats by circular_arc_exposure
  // (closed form, or quadrature to rel_tol where the arc grazes one), the expansion in closed
  // form as a trigonometric polynomial. False when the circle's box leaves the grid or the
  // radius exceeds two cells (the expansion about far-off centres would cancel).
  bool arc(const Vec2& centre, double radius, double start_angle, double sweep, double rel_tol, Value& out) const;

  bool usable() const { return usable_; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  double cell_width() const { return cell_; }

 private:
  int coefficient_count() const { return static_cast<int>(index_i_.size()); }
  bool inside(const Vec2& q) const;
  void cell_of(const Vec2& q, int& ci, int& cj) const;
  // A line or arc cut at cell edges: parameters [s0, s1] in cell (ci, cj).
  struct Piece {
    double s0, s1;
    int ci, cj;
  };
  // Sorts the cut parameters and makes the pieces between them (point_at: parameter -> point).
  template <class PointAt>
  std::vector<Piece> make_pieces(std::vector<double>& cuts, PointAt&& point_at) const;
  // A cell near pieces first..last (consecutive), not near first - 1 or last + 1.
  struct NearRun {
    size_t first, last, cell;
  };
  std::vector<NearRun> near_runs(const std::vector<Piece>& pieces) const;

  bool usable_ = false;
  Options options_;
  double floor_ = 0.0;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  // CSR per cell, row-major: cell c's threats are px_[start_[c] .. start_[c + 1]).
  std::vector<int> start_;
  std::vector<double> px_, py_, strength_;
  // Per cell: the coefficients L_ij (i >= j, i + j <= order) of
  //     far(z) = Re sum_{i,j} w_ij L_ij delta^i conj(delta)^j,  delta = z - centre (complex),
  // w_ij = 1 on the diagonal, 2 off it (L_ji = conj(L_ij)); then the bound B of the cell.
  std::vector<int> index_i_, index_j_;
  std::vector<std::complex<double>> local_;  // cell-major, coefficient_count() per cell
  std::vector<double> bound_;
};

}  // namespace cti
