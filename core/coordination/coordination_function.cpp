#include "core/coordination/coordination_function.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/trajectory/path_jog.hpp"
#include "core/trajectory/trajectory_builder.hpp"

namespace cti {

std::vector<Interval> merge_intervals(std::vector<Interval> v) {
  std::sort(v.begin(), v.end(), [](const Interval& x, const Interval& y) {
    return x.lo < y.lo || (x.lo == y.lo && x.hi < y.hi);
  });
  std::vector<Interval> out;
  for (const Interval& i : v) {
    if (!out.empty() && i.lo <= out.back().hi) out.back().hi = std::max(out.back().hi, i.hi);
    else out.push_back(i);
  }
  return out;
}

std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  std::vector<Interval> out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].lo, b[j].lo), hi = std::min(a[i].hi, b[j].hi);
    if (lo <= hi) out.push_back({lo, hi});
    (a[i].hi < b[j].hi) ? ++i : ++j;
  }
  return out;
}

CoordinationFunction::CoordinationFunction(int vehicle, double t0,
                                           std::vector<CoordinationPiece> pieces)
    : vehicle_(vehicle), t0_(t0), pieces_(std::move(pieces)) {
  for (const CoordinationPiece& p : pieces_) {
    if (!(p.tot_min > t0) || !(p.tot_max >= p.tot_min) || !std::isfinite(p.a) ||
        !std::isfinite(p.b) || !std::isfinite(p.c))
      throw std::invalid_argument("CoordinationFunction: a piece has an empty interval or non-finite cost");
  }
}

double CoordinationFunction::operator()(double theta) const {
  const int p = active_piece(theta);
  return p < 0 ? std::numeric_limits<double>::infinity() : pieces_[p].cost(theta, t0_);
}

int CoordinationFunction::active_piece(double theta) const {
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const CoordinationPiece& p = pieces_[i];
    if (theta < p.tot_min || theta > p.tot_max) continue;
    const double c = p.cost(theta, t0_);
    if (c < best_cost) best_cost = c, best = static_cast<int>(i);
  }
  return best;
}

std::vector<Interval> CoordinationFunction::feasible_set() const {
  std::vector<Interval> v;
  for (const CoordinationPiece& p : pieces_) v.push_back({p.tot_min, p.tot_max});
  return merge_intervals(v);
}

CostParameters cost_parameters(const Scenario& s, const VehicleSpec& v) {
  return {s.weights.w_L, s.weights.w_T, s.weights.w_F, s.weights.v_ref_for(v)};
}

CoordinationFunction build_coordination_function(int vehicle, const VehicleSpec& spec,
                                                 const VehicleState& state, double t0,
                                                 const std::vector<CandidatePath>& candidates,
                                                 const CostParameters& w,
                                                 const ThreatField& threats,
                                                 const ExposureOptions& exposure,
                                                 const Rect& field,
                                                 const CoordinationOptions& options) {
  std::vector<CoordinationPiece> pieces;
  // The start turn is costed at the middle speed's radius; the trajectory step then fixes the
  // speed so that the true flown length is covered in exactly the coordinated time.
  // The flown length is the length of the trajectory the vehicle will really fly: start turn
  // included and, where corners crowd a segment and length matching fails, what the fillets
  // achieve. It depends on the speed through the turn radius, weakly, so the interval ends use
  // the exact L(v_max) / v_max and L(v_min) / v_min (every TOT in between then has a speed in
  // range) and the cost uses L at the middle speed.
  auto flown = [&](const CandidatePath& cand, double v) {
    if (!options.count_start_turn) return cand.length;
    std::vector<Vec2> wp = cand.waypoints;
    wp.front() = state.position;
    return build_length_matched_trajectory(wp, state.heading, v, spec.psi_dot_max, t0)
        .trajectory.length();
  };
  for (size_t ci = 0; ci < candidates.size(); ++ci) {
    const CandidatePath& cand = candidates[ci];
    if (cand.waypoints.size() < 2 || !(cand.length > 0.0)) continue;
    const double L = flown(cand, spec.v_mid());
    const double E = cand.exposure;
    CoordinationPiece p;
    p.candidate = static_cast<int>(ci);
    p.length = L;
    p.exposure = E;
    // Normally L(v_max) / v_max < L(v_min) / v_min; where a larger turn radius forces longer
    // transitions the order can flip. Every time between the two is still reachable
    // (realise_vehicle_plan handles the jumps in L), so keep the interval they span.
    const double t_fast = t0 + flown(cand, spec.v_max) / spec.v_max;
    const double t_slow = t0 + flown(cand, spec.v_min) / spec.v_min;
    p.tot_min = std::min(t_fast, t_slow);
    p.tot_max = std::max(t_fast, t_slow);
    p.a = w.w_L * L;
    p.b = w.w_T * E * w.v_ref / L;
    p.c = w.w_F * L * L * L / (w.v_ref * w.v_ref);
    pieces.push_back(p);

    if (options.with_extension) {
      const double L_slow = flown(cand, spec.v_min);
      double extra = std::isfinite(options.extension_reference_tot)
                         ? spec.v_min * (options.extension_reference_tot - t0) - L_slow
                         : 0.0;
      if (!(extra > 1e-3 * L_slow)) extra = 0.1 * L_slow;
      std::vector<Vec2> wp = cand.waypoints;
      wp.front() = state.position;
      const JogChoice jog = best_jog(wp, extra, field, threats, exposure);
      // Exposure added per metre of jog; a jog that happens to move away from threats is
      // costed at zero rather than as a gain, so extension pieces never decrease.
      const double best_rho = std::max(0.0, (jog.exposure - E) / extra);
      const int best = jog.segment;
      if (best >= 0) {
        CoordinationPiece x;
        x.candidate = static_cast<int>(ci);
        x.extension = true;
        x.exposure = E;
        x.jog_segment = best;
        x.jog_side = jog.side;
        x.jog_density = best_rho;
        x.tot_min = p.tot_max;
        // Flown at v_min, so the jog starts from the v_min length.
        x.length = L_slow;
        x.tot_max = std::numeric_limits<double>::infinity();
        const double vm = spec.v_min;
        x.a = w.w_T * (w.v_ref / vm) * (E - best_rho * x.length);
        x.b = w.w_L * vm + w.w_T * w.v_ref * best_rho + w.w_F * vm * vm * vm / (w.v_ref * w.v_ref);
        x.c = 0.0;
        pieces.push_back(x);
      }
    }
  }
  return CoordinationFunction(vehicle, t0, std::move(pieces));
}

// Wire format (little-endian as the host writes it; all vehicles are alike here):
//   int32 vehicle, int32 piece count, float64 t0, then per piece 5 x float64
//   (tot_min, tot_max, a, b, c). An unbounded tot_max is sent as +infinity.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f) {
  std::vector<std::uint8_t> out;
  auto put = [&out](const void* p, size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  const std::int32_t vehicle = f.vehicle();
  const std::int32_t n = static_cast<std::int32_t>(f.pieces().size());
  const double t0 = f.t0();
  put(&vehicle, 4);
  put(&n, 4);
  put(&t0, 8);
  for (const CoordinationPiece& p : f.pieces()) {
    const double v[5] = {p.tot_min, p.tot_max, p.a, p.b, p.c};
    put(v, sizeof v);
  }
  return out;
}

CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 16) throw std::invalid_argument("coordination message too short");
  std::int32_t vehicle = 0, n = 0;
  double t0 = 0.0;
  std::memcpy(&vehicle, bytes.data(), 4);
  std::memcpy(&n, bytes.data() + 4, 4);
  std::memcpy(&t0, bytes.data() + 8, 8);
  if (n < 0 || bytes.size() != 16 + static_cast<size_t>(n) * 40)
    throw std::invalid_argument("coordination message has the wrong length for its piece count");
  std::vector<CoordinationPiece> pieces(static_cast<size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    double v[5];
    std::memcpy(v, bytes.data() + 16 + 40 * static_cast<size_t>(i), sizeof v);
    pieces[i].tot_min = v[0];
    pieces[i].tot_max = v[1];
    pieces[i].a = v[2];
    pieces[i].b = v[3];
    pieces[i].c = v[4];
  }
  return CoordinationFunction(vehicle, t0, std::move(pieces));
}

}  // namespace cti
