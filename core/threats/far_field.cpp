#include "core/threats/far_field.hpp"

#include "core/threats/arc_exposure.hpp"
#include "core/threats/line_exposure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <unsupported/Eigen/FFT>

// Why the bound holds.
//
// Write points as complex numbers. A query z lies in cell c (centre z_c), a source y of
// strength s in cell c' (centre y_c'), the two cells at Chebyshev index distance D > R (R =
// near_cells), w the cell width. With X = z_c - y_c' and delta = (z - z_c) - (y - y_c'):
//     |X| >= D w >= (R + 1) w,   |delta| <= sqrt(2) w   (each offset is within half a diagonal),
// so rho = |delta| / |X| <= sqrt(2) / (R + 1) < 1, and |z - y| >= (D - 1) w >= R w: with the
// distance floor at most R w the far kernel is exactly 1 / |z - y|^4 = (X + delta)^-2
// conj(X + delta)^-2. Both factors are binomial series that converge absolutely for rho < 1:
//     1 / |X + delta|^4 = sum_{a,b >= 0} (a+1)(b+1) (-delta)^a (-conj delta)^b X^(-2-a) conj(X)^(-2-b).
// The terms with a + b = m together have modulus at most
//     sum_{a+b=m} (a+1)(b+1) rho^m / |X|^4 = C(m+3, 3) rho^m / |X|^4,
// so keeping a + b <= p errs by at most T_p(rho) / |X|^4, T_p(rho) = sum_{m>p} C(m+3,3) rho^m,
// which grows with rho; rho <= sqrt(2) w / |X| gives a bound kB(X) that depends on the cells
// alone. Summed over the sources: |far(z) - truncated(z)| <= B(c) = sum_{c' far} S(c') kB(X_cc'),
// S the cell's strength. The truncated sum separates exactly: with -delta = d_s - d_q
// (d_s = y - y_c', d_q = z - z_c) and the binomial theorem,
//     truncated(z) = sum_{i+j<=p} L_ij(c) d_q^i conj(d_q)^j,
//     L_ij(c) = (-1)^(i+j) sum_{a>=i, b>=j, a+b<=p} (a+1)(b+1) C(a,i) C(b,j)
//               sum_{c'} G_ab(c - c') M_{a-i,b-j}(c'),
// G_ab(Delta) = X^(-2-a) conj(X)^(-2-b) for far Delta (0 near), M_uv(c') = sum s d_s^u conj(d_s)^v:
// convolutions over the cell grid, done by FFT. The FFT's rounding adds an absolute error per
// entry of at most about eps log2(n) ||G||_2 ||M||_2 (the classical bound for FFT convolution,
// ||.||_2 over the grid); ten times that, summed over the terms and weighted by the largest
// |d_q|^(i+j), is added to every B. The near cells are summed exactly. So with
//     value = near + Re truncated - B,   exact - value lies in [0, 2 B].
// Lines and arcs: cut where they cross cell edges, every point of a piece lies in (the closure
// of) one cell c, so the inequality holds pointwise on the piece with that cell's B and
// integrates to [0, 2 B length]. The near threats are integrated by the closed forms of
// line_exposure_kernel and circular_arc_exposure (the latter's quadrature, for a threat the
// arc grazes, to its rel_tol) and the truncated expansion exactly, as a polynomial in the
// arc length or a trigonometric polynomial in the angle.

namespace cti {

namespace {

using Complex = std::complex<double>;

// The smallest 2^a 3^b 5^c >= n (sizes the FFT handles fast).
int nice_size(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int f : {2, 3, 5})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// T_p(rho) = sum_{m>p} C(m+3,3) rho^m, summed directly (the closed form (1 - rho)^-4 minus the
// head cancels for small rho). Term m+1 is term m times r_m = rho (m + 4) / (m + 1), which
// falls with m, so once r_m < 1 the rest after term m is at most term * r_m / (1 - r_m).
double tail_factor(int p, double rho) {
  if (!(rho < 1.0)) return std::numeric_limits<double>::infinity();
  double term = binomial(p + 4, 3) * std::pow(rho, p + 1);
  double sum = 0.0;
  for (int m = p + 1; m < p + 100000; ++m) {
    sum += term;
    const double r = rho * (m + 4.0) / (m + 1.0);
    term *= r;
    if (r < 1.0 && term <= 1e-17 * sum) return sum + term / (1.0 - r);
  }
  return std::numeric_limits<double>::infinity();
}

// A complex array of px * py entries, row-major, and its 2-D transforms.
class Fft2 {
 public:
  Fft2(int px, int py) : px_(px), py_(py), row_(px), col_(py), out_row_(px), out_col_(py) {}
  size_t size() const { return static_cast<size_t>(px_) * py_; }
  // rows_used: rows at or beyond it are zero on input (forward only), their transforms skipped.
  void forward(std::vector<Complex>& a, int rows_used) { transform(a, false, rows_used); }
  void inverse(std::vector<Complex>& a) { transform(a, true, py_); }

 private:
  void transform(std::vector<Complex>& a, bool inv, int rows_used) {
    for (int j = 0; j < rows_used; ++j) {
      std::copy(a.begin() + static_cast<ptrdiff_t>(j) * px_, a.begin() + static_cast<ptrdiff_t>(j + 1) * px_, row_.begin());
      if (inv) fft_x_.inv(out_row_, row_);
      else fft_x_.fwd(out_row_, row_);
      std::copy(out_row_.begin(), out_row_.end(), a.begin() + static_cast<ptrdiff_t>(j) * px_);
    }
    for (int i = 0; i < px_; ++i) {
      for (int j = 0; j < py_; ++j) col_[j] = a[static_cast<size_t>(j) * px_ + i];
      if (inv) fft_y_.inv(out_col_, col_);
      else fft_y_.fwd(out_col_, col_);
      for (int j = 0; j < py_; ++j) a[static_cast<size_t>(j) * px_ + i] = out_col_[j];
    }
  }
  int px_, py_;
  Eigen::FFT<double> fft_x_, fft_y_;
  std::vector<Complex> row_, col_, out_row_, out_col_;
};

double norm2(const std::vector<Complex>& a) {
  double s = 0.0;
  for (const Complex& v : a) s += std::norm(v);
  return std::sqrt(s);
}

}  // namespace

FarField::FarField(const std::vector<Threat>& threats, double distance_floor)
    : FarField(threats, distance_floor, Options{}) {}

FarField::FarField(const std::vector<Threat>& threats, double distance_floor, const Options& options)
    : options_(options), floor_(distance_floor) {
  const int p = options.order, R = options.near_cells;
  if (p < 0 || p > 16 || R < 1 || !(options.threats_per_cell > 0.0))
    throw std::invalid_argument("FarField: order must be in [0, 16], near_cells >= 1, threats_per_cell > 0");
  if (threats.empty()) return;
  Vec2 lo = threats.front().position, hi = lo;
  for (const Threat& t : threats) {
    lo = lo.cwiseMin(t.position);
    hi = hi.cwiseMax(t.position);
  }
  const Vec2 span = hi - lo;
  const double area = std::max(span.x(), 1e-9) * std::max(span.y(), 1e-9);
  cell_ = std::sqrt(options.threats_per_cell * area / static_cast<double>(threats.size()));
  cell_ = std::max({cell_, 1e-6 * std::max(span.x(), span.y()), 1e-12});
  // A margin of cells around the threats, so that queries just outside them (the field's
  // border edges) still find a cell.
  const double margin = std::max(2.0 * cell_, 0.05 * std::max(span.x(), span.y()));
  lo -= Vec2::Constant(margin);
  hi += Vec2::Constant(margin);
  const Vec2 box = hi - lo;
  const double max_cells = 4.0 * static_cast<double>(threats.size()) + 64.0;
  while ((std::floor(box.x() / cell_) + 1.0) * (std::floor(box.y() / cell_) + 1.0) > max_cells) cell_ *= 2.0;
  if (distance_floor > R * cell_) return;  // the floor would reach into the far cells
  origin_ = lo;
  nx_ = static_cast<int>(std::floor(box.x() / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(box.y() / cell_)) + 1;
  if (nx_ <= R + 1 && ny_ <= R + 1) return;  // every cell is near every other: nothing is far

  // Threats bucketed by cell.
  const size_t cells = static_cast<size_t>(nx_) * ny_;
  auto cell_of = [&](const Vec2& q) {
    const int i = std::clamp(static_cast<int>(std::floor((q.x() - origin_.x()) / cell_)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor((q.y() - origin_.y()) / cell_)), 0, ny_ - 1);
    return static_cast<size_t>(j) * nx_ + i;
  };
  std::vector<size_t> cell_index(threats.size());
  start_.assign(cells + 1, 0);
  for (size_t k = 0; k < threats.size(); ++k) {
    cell_index[k] = cell_of(threats[k].position);
    ++start_[cell_index[k] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  px_.resize(threats.size());
  py_.resize(threats.size());
  strength_.resize(threats.size());
  {
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < threats.size(); ++k) {
      const int at = fill[cell_index[k]]++;
      px_[at] = threats[k].position.x(), py_[at] = threats[k].position.y(), strength_[at] = threats[k].strength;
    }
  }
  auto centre = [&](int i, int j) {
    return Complex(origin_.x() + (i + 0.5) * cell_, origin_.y() + (j + 0.5) * cell_);
  };

  // Coefficient layout: (i, j) with i >= j, i + j <= p.
  std::vector<int> coeff_of((p + 1) * (p + 1), -1);
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= i && i + j <= p; ++j) {
      coeff_of[i * (p + 1) + j] = static_cast<int>(index_i_.size());
      index_i_.push_back(i);
      index_j_.push_back(j);
    }
  const int K = coefficient_count();

  const int PX = nice_size(2 * nx_ - 1), PY = nice_size(2 * ny_ - 1);
  Fft2 fft(PX, PY);
  const size_t P = fft.size();
  auto at = [&](int i, int j) { return static_cast<size_t>(j) * PX + i; };
  auto negated = [&](size_t k) {
    const int i = static_cast<int>(k % PX), j = static_cast<int>(k / PX);
    return at((PX - i) % PX, (PY - j) % PY);
  };

  // Source moments M_uv (u >= v; M_vu = conj M_uv), transformed.
  std::vector<std::vector<Complex>> moment(K, std::vector<Complex>(P));
  std::vector<double> moment_norm(K);
  for (int cj = 0; cj < ny_; ++cj)
    for (int ci = 0; ci < nx_; ++ci) {
      const size_t c = static_cast<size_t>(cj) * nx_ + ci;
      const Complex zc = centre(ci, cj);
      for (int k = start_[c]; k < start_[c + 1]; ++k) {
        const Complex d = Complex(px_[k], py_[k]) - zc;
        const Complex dc = std::conj(d);
        // powers of d and conj d
        Complex pw[17], pwc[17];
        pw[0] = pwc[0] = 1.0;
        for (int e = 1; e <= p; ++e) pw[e] = pw[e - 1] * d, pwc[e] = pwc[e - 1] * dc;
        for (int m = 0; m < K; ++m) moment[m][at(ci, cj)] += strength_[k] * pw[index_i_[m]] * pwc[index_j_[m]];
      }
    }
  for (int m = 0; m < K; ++m) {
    moment_norm[m] = norm2(moment[m]);
    fft.forward(moment[m], ny_);
  }
  auto moment_l2 = [&](int u, int v) { return moment_norm[u >= v ? coeff_of[u * (p + 1) + v] : coeff_of[v * (p + 1) + u]]; };

  // Far kernels G_ab, one at a time, into the local coefficients. G_ba = conj(G_ab), whose
  // transform is conj of G_ab's at the negated frequency: one transform serves both.
  const double eps = std::numeric_limits<double>::epsilon();
  const double fft_error = 10.0 * eps * std::log2(static_cast<double>(P));
  const double offset_max = cell_ / std::sqrt(2.0);  // the largest |d_q|
  double allowance = 0.0;
  std::vector<std::vector<Complex>> acc(K, std::vector<Complex>(P));
  std::vector<uint32_t> neg(P);
  for (size_t k = 0; k < P; ++k) neg[k] = static_cast<uint32_t>(negated(k));
  // 1 / X at every far offset (0 elsewhere); the kernels are its powers.
  std::vector<Complex> inverse_offset(P);
  auto far = [&](int di, int dj) { return std::max(std::abs(di), std::abs(dj)) > R; };
  for (int dj = -(ny_ - 1); dj <= ny_ - 1; ++dj)
    for (int di = -(nx_ - 1); di <= nx_ - 1; ++di)
      if (far(di, dj)) inverse_offset[at((di + PX) % PX, (dj + PY) % PY)] = 1.0 / Complex(di * cell_, dj * cell_);
  std::vector<Complex> g(P), g_flip(P);
  // acc[m] += coef * kernel * moment, written out in reals (no complex-multiply NaN checks);
  // the moments with u < v are the conjugates of the (v, u) ones at the negated frequency.
  const auto accumulate = [&](std::vector<Complex>& out, double coef, const std::vector<Complex>& kernel, int u, int v) {
    double* o = reinterpret_cast<double*>(out.data());
    const double* x = reinterpret_cast<const double*>(kernel.data());
    if (u >= v) {
      const double* y = reinterpret_cast<const double*>(moment[coeff_of[u * (p + 1) + v]].data());
      for (size_t k = 0; k < P; ++k) {
        const double re = x[2 * k] * y[2 * k] - x[2 * k + 1] * y[2 * k + 1];
        const double im = x[2 * k] * y[2 * k + 1] + x[2 * k + 1] * y[2 * k];
        o[2 * k] += coef * re;
        o[2 * k + 1] += coef * im;
      }
      return;
    }
    const double* y = reinterpret_cast<const double*>(moment[coeff_of[v * (p + 1) + u]].data());
    for (size_t k = 0; k < P; ++k) {
      const size_t n = neg[k];
      const double yr = y[2 * n], yi = -y[2 * n + 1];
      o[2 * k] += coef * (x[2 * k] * yr - x[2 * k + 1] * yi);
      o[2 * k + 1] += coef * (x[2 * k] * yi + x[2 * k + 1] * yr);
    }
  };
  const auto add_kernel = [&](int a, int b, const std::vector<Complex>& kernel, double g_l2) {
    for (int m = 0; m < K; ++m) {
      const int i = index_i_[m], j = index_j_[m];
      if (i > a || j > b) continue;
      const double coef = ((i + j) % 2 ? -1.0 : 1.0) * (a + 1) * (b + 1) * binomial(a, i) * binomial(b, j);
      const int u = a - i, v = b - j;
      accumulate(acc[m], coef, kernel, u, v);
      allowance += (i == j ? 1.0 : 2.0) * std::abs(coef) * fft_error * g_l2 * moment_l2(u, v) *
                   std::pow(offset_max, i + j);
    }
  };
  for (int a = 0; a <= p; ++a)
    for (int b = 0; b <= a && a + b <= p; ++b) {
      // X^(-2-a) conj(X)^(-2-b) = |1/X|^(2 (2 + b)) (1/X)^(a - b), a >= b.
      for (size_t k = 0; k < P; ++k) {
        const Complex inv = inverse_offset[k];
        const double m2 = std::norm(inv);
        double scale = m2 * m2;
        for (int e = 0; e < b; ++e) scale *= m2;
        Complex pw(scale, 0.0);
        for (int e = 0; e < a - b; ++e) pw *= inv;
        g[k] = pw;
      }
      const double g_l2 = norm2(g);
      fft.forward(g, PY);
      add_kernel(a, b, g, g_l2);
      if (a == b) continue;
      for (size_t k = 0; k < P; ++k) g_flip[k] = std::conj(g[neg[k]]);
      add_kernel(b, a, g_flip, g_l2);
    }
  std::vector<Complex>().swap(inverse_offset);
  std::vector<Complex>().swap(g_flip);
  std::vector<uint32_t>().swap(neg);
  local_.assign(cells * K, Complex(0.0));
  for (int m = 0; m < K; ++m) {
    fft.inverse(acc[m]);
    for (int cj = 0; cj < ny_; ++cj)
      for (int ci = 0; ci < nx_; ++ci) local_[(static_cast<size_t>(cj) * nx_ + ci) * K + m] = acc[m][at(ci, cj)];
    std::vector<Complex>().swap(acc[m]);
  }

  // The truncation bound: B = S convolved with kB, plus the rounding allowance. kB >= 0 and
  // S >= 0, so the transform's own rounding is covered by the same allowance (counted here once
  // more for this convolution).
  std::vector<Complex> s(P), kb(P);
  for (int cj = 0; cj < ny_; ++cj)
    for (int ci = 0; ci < nx_; ++ci) {
      const size_t c = static_cast<size_t>(cj) * nx_ + ci;
      double total = 0.0;
      for (int k = start_[c]; k < start_[c + 1]; ++k) total += strength_[k];
      s[at(ci, cj)] = total;
    }
  for (int dj = -(ny_ - 1); dj <= ny_ - 1; ++dj)
    for (int di = -(nx_ - 1); di <= nx_ - 1; ++di) {
      if (!far(di, dj)) continue;
      const double r = std::hypot(di * cell_, dj * cell_);
      kb[at((di + PX) % PX, (dj + PY) % PY)] = tail_factor(p, std::sqrt(2.0) * cell_ / r) / (r * r * r * r);
    }
  allowance += fft_error * norm2(s) * norm2(kb);
  fft.forward(s, ny_);
  fft.forward(kb, PY);
  for (size_t k = 0; k < P; ++k) s[k] *= kb[k];
  fft.inverse(s);
  bound_.resize(cells);
  for (int cj = 0; cj < ny_; ++cj)
    for (int ci = 0; ci < nx_; ++ci)
      bound_[static_cast<size_t>(cj) * nx_ + ci] = std::max(s[at(ci, cj)].real(), 0.0) + 2.0 * allowance;
  usable_ = true;
}

bool FarField::options_for(double tail_tol, Options& out) {
  out = Options{};
  if (tail_tol >= 5e-5) out.order = 6;
  else if (tail_tol >= 5e-7) out.order = 10;
  else if (tail_tol >= 5e-9) out.order = 14;
  else return false;
  return true;
}

std::shared_ptr<const FarField> FarField::shared(const std::vector<Threat>& threats, double distance_floor,
                                                 double tail_tol) {
  Options options;
  if (!options_for(tail_tol, options)) return nullptr;
  // The last request's threats (position and strength: all the field depends on), its floor,
  // order and field, held weakly.
  static std::mutex mutex;
  static std::vector<double> last_threats;
  static double last_floor = 0.0;
  static int last_order = -1;
  static std::weak_ptr<const FarField> last;
  std::vector<double> key;
  key.reserve(3 * threats.size());
  for (const Threat& t : threats) key.insert(key.end(), {t.position.x(), t.position.y(), t.strength});
  std::lock_guard<std::mutex> lock(mutex);
  auto held = last.lock();
  if (!(held && distance_floor == last_floor && options.order == last_order && key == last_threats)) {
    held = std::make_shared<const FarField>(threats, distance_floor, options);
    last = held;
    last_threats = std::move(key);
    last_floor = distance_floor;
    last_order = options.order;
  }
  return held->usable() ? held : nullptr;
}

bool FarField::intensity(const Vec2& q, Value& out) const {
  if (!usable_) return false;
  const double fx = (q.x() - origin_.x()) / cell_, fy = (q.y() - origin_.y()) / cell_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return false;  // NaN included
  const int ci = static_cast<int>(fx), cj = static_cast<int>(fy);
  const int R = options_.near_cells;
  const int i0 = std::max(ci - R, 0), i1 = std::min(ci + R, nx_ - 1);
  const double floor2 = floor_ * floor_;
  const double x = q.x(), y = q.y();
  double near = 0.0;
  int visited = 0;
  for (int j = std::max(cj - R, 0); j <= std::min(cj + R, ny_ - 1); ++j) {
    const int k0 = start_[static_cast<size_t>(j) * nx_ + i0], k1 = start_[static_cast<size_t>(j) * nx_ + i1 + 1];
    for (int k = k0; k < k1; ++k) {
      const double dx = x - px_[k], dy = y - py_[k];
      const double d2 = std::max(dx * dx + dy * dy, floor2);
      near += strength_[k] / (d2 * d2);
    }
    visited += k1 - k0;
  }
  const size_t c = static_cast<size_t>(cj) * nx_ + ci;
  const int K = coefficient_count();
  const Complex d(x - (origin_.x() + (ci + 0.5) * cell_), y - (origin_.y() + (cj + 0.5) * cell_));
  const Complex dc = std::conj(d);
  Complex pw[17], pwc[17];
  pw[0] = pwc[0] = 1.0;
  for (int e = 1; e <= options_.order; ++e) pw[e] = pw[e - 1] * d, pwc[e] = pwc[e - 1] * dc;
  const Complex* L = &local_[c * K];
  double far = 0.0;
  for (int m = 0; m < K; ++m) {
    const double term = (L[m] * pw[index_i_[m]] * pwc[index_j_[m]]).real();
    far += index_i_[m] == index_j_[m] ? term : 2.0 * term;
  }
  out.value = near + far - bound_[c];
  out.gap = 2.0 * bound_[c];
  out.visited = visited;
  return true;
}

bool FarField::segment(const Vec2& a, const Vec2& b, Value& out) const {
  if (!usable_) return false;
  if (!inside(a) || !inside(b)) return false;  // the grid is a box: then so is every point between
  out = Value{};
  const Vec2 d = b - a;
  const double L = d.norm();
  if (!(L > 0.0)) return true;
  const Vec2 u = d / L;

  // Pieces: the parameters where the segment crosses a cell edge, in order.
  std::vector<double> cuts{0.0, L};
  const auto crossings = [&](double a0, double u0, double o) {
    if (u0 == 0.0) return;
    const double f0 = (a0 - o) / cell_, f1 = (a0 + L * u0 - o) / cell_;
    for (double k = std::ceil(std::min(f0, f1)); k <= std::floor(std::max(f0, f1)); k += 1.0) {
      const double t = (o + k * cell_ - a0) / u0;
      if (t > 0.0 && t < L) cuts.push_back(t);
    }
  };
  crossings(a.x(), u.x(), origin_.x());
  crossings(a.y(), u.y(), origin_.y());
  const std::vector<Piece> pieces = make_pieces(cuts, [&](double t) { return a + t * u; });

  // Near: in closed form over each run.
  double near = 0.0;
  int visited = 0;
  for (const NearRun& run : near_runs(pieces)) {
    const double t0 = pieces[run.first].s0, t1 = pieces[run.last].s1;
    for (int j = start_[run.cell]; j < start_[run.cell + 1]; ++j) {
      const double qx = px_[j] - a.x(), qy = py_[j] - a.y();
      const double along = qx * u.x() + qy * u.y();
      const double h = std::abs(u.x() * qy - u.y() * qx);
      near += strength_[j] * line_exposure_kernel(t0 - along, t1 - along, h, floor_);
    }
    visited += start_[run.cell + 1] - start_[run.cell];
  }

  // Far: the local expansion on each piece, delta(s) = e + s U for s in [0, len].
  const int p = options_.order, K = coefficient_count();
  double far = 0.0, bound = 0.0;
  for (const Piece& pc : pieces) {
    const double len = pc.s1 - pc.s0;
    const size_t c = static_cast<size_t>(pc.cj) * nx_ + pc.ci;
    const Vec2 from = a + pc.s0 * u;
    const Complex e(from.x() - (origin_.x() + (pc.ci + 0.5) * cell_), from.y() - (origin_.y() + (pc.cj + 0.5) * cell_));
    const Complex U(u.x(), u.y());
    // poly[i][r]: the coefficient of s^r in (e + s U)^i; conj for (conj e + s conj U)^j.
    Complex poly[17][17];
    poly[0][0] = 1.0;
    for (int i = 1; i <= p; ++i)
      for (int r = 0; r <= i; ++r)
        poly[i][r] = (r < i ? poly[i - 1][r] * e : Complex(0.0)) + (r > 0 ? poly[i - 1][r - 1] * U : Complex(0.0));
    double len_pow[34];
    len_pow[0] = len;
    for (int r = 1; r <= 2 * p; ++r) len_pow[r] = len_pow[r - 1] * len;  // len^(r + 1)
    const Complex* Lc = &local_[c * K];
    for (int m = 0; m < K; ++m) {
      const int i = index_i_[m], j = index_j_[m];
      Complex integral(0.0);
      for (int r = 0; r <= i; ++r)
        for (int t = 0; t <= j; ++t) integral += poly[i][r] * std::conj(poly[j][t]) * (len_pow[r + t] / (r + t + 1));
      const double term = (Lc[m] * integral).real();
      far += i == j ? term : 2.0 * term;
    }
    bound += bound_[c] * len;
  }
  out.value = near + far - bound;
  out.gap = 2.0 * bound;
  out.visited = visited;
  return true;
}

bool FarField::inside(const Vec2& q) const {
  const double fx = (q.x() - origin_.x()) / cell_, fy = (q.y() - origin_.y()) / cell_;
  return fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_;  // false for NaN
}

void FarField::cell_of(const Vec2& q, int& ci, int& cj) const {
  ci = std::clamp(static_cast<int>((q.x() - origin_.x()) / cell_), 0, nx_ - 1);
  cj = std::clamp(static_cast<int>((q.y() - origin_.y()) / cell_), 0, ny_ - 1);
}

template <class PointAt>
std::vector<FarField::Piece> FarField::make_pieces(std::vector<double>& cuts, PointAt&& point_at) const {
  std::sort(cuts.begin(), cuts.end());
  std::vector<Piece> pieces;
  pieces.reserve(cuts.size());
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (!(cuts[k + 1] > cuts[k])) continue;
    int ci, cj;
    cell_of(point_at(0.5 * (cuts[k] + cuts[k + 1])), ci, cj);
    pieces.push_back({cuts[k], cuts[k + 1], ci, cj});
  }
  return pieces;
}

// Each cell of a piece's near zone that was not near the previous piece starts a run of the
// consecutive pieces it is near to; a cell may have several runs (an arc can leave and come
// back), a line's are one per cell (the Chebyshev distance from a fixed cell to the cells a
// line passes is quasi-convex along it). Sorted by (first, last, cell).
std::vector<FarField::NearRun> FarField::near_runs(const std::vector<Piece>& pieces) const {
  const int R = options_.near_cells;
  const auto near_to = [&](const Piece& pc, int x, int y) { return std::max(std::abs(x - pc.ci), std::abs(y - pc.cj)) <= R; };
  std::vector<NearRun> runs;
  for (size_t k = 0; k < pieces.size(); ++k) {
    const Piece& pc = pieces[k];
    for (int y = std::max(pc.cj - R, 0); y <= std::min(pc.cj + R, ny_ - 1); ++y)
      for (int x = std::max(pc.ci - R, 0); x <= std::min(pc.ci + R, nx_ - 1); ++x) {
        if (k > 0 && near_to(pieces[k - 1], x, y)) continue;
        const size_t c = static_cast<size_t>(y) * nx_ + x;
        if (start_[c] == start_[c + 1]) continue;
        size_t e = k;
        while (e + 1 < pieces.size() && near_to(pieces[e + 1], x, y)) ++e;
        runs.push_back({k, e, c});
      }
  }
  std::sort(runs.begin(), runs.end(), [](const NearRun& l, const NearRun& r) {
    return std::tie(l.first, l.last, l.cell) < std::tie(r.first, r.last, r.cell);
  });
  return runs;
}

bool FarField::arc(const Vec2& centre, double radius, double start_angle, double sweep, double rel_tol,
                   Value& out) const {
  if (!usable_) return false;
  if (!(radius > 0.0) || !(radius <= 2.0 * cell_) || !std::isfinite(start_angle) || !(std::abs(sweep) <= 2.0 * M_PI))
    return false;
  const Vec2 reach = Vec2::Constant(radius);
  if (!inside(centre - reach) || !inside(centre + reach)) return false;
  out = Value{};
  const double lo = sweep >= 0.0 ? start_angle : start_angle + sweep, span = std::abs(sweep);
  if (!(span > 0.0)) return true;
  const double hi = lo + span;

  // Pieces: the angles where the circle crosses a cell edge, in order.
  std::vector<double> cuts{lo, hi};
  const auto crossings = [&](double c0, double o, bool along_x) {
    for (double k = std::ceil((c0 - radius - o) / cell_); k <= std::floor((c0 + radius - o) / cell_); k += 1.0) {
      const double ratio = (o + k * cell_ - c0) / radius;
      if (!(std::abs(ratio) < 1.0)) continue;
      // x = c0 + r cos u: u = +-acos(ratio); y = c0 + r sin u: u = asin(ratio), pi - asin(ratio).
      const double base = along_x ? std::acos(ratio) : std::asin(ratio);
      for (double u : along_x ? std::array<double, 2>{base, -base} : std::array<double, 2>{base, M_PI - base})
        for (double v = u + 2.0 * M_PI * std::ceil((lo - u) / (2.0 * M_PI)); v < hi; v += 2.0 * M_PI)
          if (v > lo) cuts.push_back(v);
    }
  };
  crossings(centre.x(), origin_.x(), true);
  crossings(centre.y(), origin_.y(), false);
  const std::vector<Piece> pieces =
      make_pieces(cuts, [&](double v) { return Vec2(centre + radius * Vec2(std::cos(v), std::sin(v))); });

  // Near: the threats of the cells whose runs span the same pieces, together over them.
  const std::vector<NearRun> runs = near_runs(pieces);
  int visited = 0;
  for (const NearRun& run : runs) visited += start_[run.cell + 1] - start_[run.cell];
  double near = 0.0;
  std::vector<Threat> group;
  for (size_t g = 0; g < runs.size();) {
    size_t h = g;
    group.clear();
    for (; h < runs.size() && runs[h].first == runs[g].first && runs[h].last == runs[g].last; ++h)
      for (int j = start_[runs[h].cell]; j < start_[runs[h].cell + 1]; ++j) {
        Threat t;
        t.position = Vec2(px_[j], py_[j]);
        t.strength = strength_[j];
        group.push_back(t);
      }
    const double u0 = pieces[runs[g].first].s0, u1 = pieces[runs[g].last].s1;
    near += circular_arc_exposure(group, centre, radius, u0, u1 - u0, floor_, rel_tol);
    g = h;
  }

  const int p = options_.order, K = coefficient_count();
  // Far: on a piece, delta(u) = g + r e^{iu} (g = centre - cell centre), so delta^i conj(delta)^j
  // = sum_{a<=i, b<=j} C(i,a) C(j,b) g^(i-a) conj(g)^(j-b) r^(a+b) e^{i(a-b)u}, integrated
  // against r du in closed form.
  double far = 0.0, bound = 0.0;
  for (const Piece& pc : pieces) {
    const size_t c = static_cast<size_t>(pc.cj) * nx_ + pc.ci;
    const Complex gc(centre.x() - (origin_.x() + (pc.ci + 0.5) * cell_), centre.y() - (origin_.y() + (pc.cj + 0.5) * cell_));
    // E[m + p] = integral_{u0}^{u1} e^{imu} du, m in [-p, p].
    Complex E[33];
    for (int m = -p; m <= p; ++m) {
      if (m == 0) E[m + p] = pc.s1 - pc.s0;
      else E[m + p] = (std::polar(1.0, m * pc.s1) - std::polar(1.0, m * pc.s0)) / Complex(0.0, m);
    }
    Complex gp[17], gcp[17];
    double rp[33];
    gp[0] = gcp[0] = 1.0;
    rp[0] = 1.0;
    for (int e = 1; e <= p; ++e) gp[e] = gp[e - 1] * gc, gcp[e] = gcp[e - 1] * std::conj(gc);
    for (int e = 1; e <= 2 * p; ++e) rp[e] = rp[e - 1] * radius;
    const Complex* Lc = &local_[c * K];
    for (int m = 0; m < K; ++m) {
      const int i = index_i_[m], j = index_j_[m];
      Complex integral(0.0);
      for (int a = 0; a <= i; ++a)
        for (int b = 0; b <= j; ++b)
          integral += binomial(i, a) * binomial(j, b) * rp[a + b] * gp[i - a] * gcp[j - b] * E[a - b + p];
      const double term = (Lc[m] * integral).real() * radius;
      far += i == j ? term : 2.0 * term;
    }
    bound += bound_[c] * radius * (pc.s1 - pc.s0);
  }
  out.value = near + far - bound;
  out.gap = 2.0 * bound;
  out.visited = visited;
  return true;
}

}  // namespace cti
