#include "core/coordination/loop_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace cti {

namespace {

// The least of a + b tau + c / tau^2 (convex) for tau in [lo, hi].
double piece_minimum(const CoordinationPiece& p, double lo, double hi) {
  double tau = lo;
  if (p.c > 0.0) tau = p.b > 0.0 ? std::clamp(std::cbrt(2.0 * p.c / p.b), lo, hi) : hi;
  return p.a + p.b * tau + p.c / (tau * tau);
}

// A path with a loop site: its own piece and the offered piece with the most loops there.
struct LoopGroup {
  const CoordinationPiece* base = nullptr;
  const CoordinationPiece* most = nullptr;
};

// f's loop groups, one per (path, loop centre, radius), in that order; loop pieces whose path
// has no piece of its own are left out. Detour pieces carry no loop and form none.
std::vector<LoopGroup> loop_groups(const CoordinationFunction& f) {
  std::map<int, const CoordinationPiece*> base;
  std::map<std::tuple<int, double, double, double>, const CoordinationPiece*> most;
  for (const CoordinationPiece& p : f.pieces()) {
    if (!p.extension) base.emplace(p.candidate, &p);
    if (!p.extension || !p.loop) continue;
    const auto key = std::make_tuple(p.candidate, p.loop->centre.x(), p.loop->centre.y(), p.loop->radius);
    auto it = most.find(key);
    if (it == most.end() || p.loops > it->second->loops) most[key] = &p;
  }
  std::vector<LoopGroup> out;
  for (const auto& [key, top] : most) {
    const auto b = base.find(top->candidate);
    if (b != base.end()) out.push_back({b->second, top});
  }
  return out;
}

}  // namespace

TeamCostBound::TeamCostBound(const std::vector<CoordinationFunction>& functions,
                             const std::vector<VehicleSpec>& specs, const std::vector<CostParameters>& costs)
    : functions_(&functions) {
  if (functions.size() != specs.size() || functions.size() != costs.size())
    throw std::invalid_argument("TeamCostBound: one spec and one cost per function");
  if (!functions.empty()) t0_ = functions.front().t0();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  earliest_ = -kInf;
  for (size_t i = 0; i < functions.size(); ++i) {
    double own = kInf;
    Vehicle v;
    v.w_L = costs[i].w_L;
    v.w_T_v_ref = costs[i].w_T * costs[i].v_ref;
    v.v_min = specs[i].v_min;
    v.v_max = specs[i].v_max;
    for (const CoordinationPiece& p : functions[i].pieces()) own = std::min(own, p.tot_min);
    for (const LoopGroup& g : loop_groups(functions[i]))
      v.loops.push_back({g.base->length, g.base->exposure, g.most->loop->length, g.most->loop->exposure, g.most->loops});
    earliest_ = std::max(earliest_, own);
    vehicles_.push_back(std::move(v));
  }
  // The grid spans from the earliest team time to twice as far as any offered piece reaches
  // (counts not yet offered start later still; past the grid its last time is used).
  double latest = earliest_;
  for (const CoordinationFunction& f : functions)
    for (const CoordinationPiece& p : f.pieces()) latest = std::max(latest, p.tot_max);
  // Small teams query the others exactly: cheaper than building the grid, and tighter.
  constexpr size_t kGridFromVehicles = 8;
  if (!std::isfinite(earliest_) || functions.size() < kGridFromVehicles) return;
  constexpr int kGrid = 512;
  const double span = 2.0 * (latest - earliest_);
  for (int g = 0; g < kGrid; ++g) {
    const double theta = earliest_ + span * g / (kGrid - 1);
    grid_times_.push_back(theta);
    std::vector<double> row;
    double total = 0.0;
    for (size_t j = 0; j < vehicles_.size(); ++j) {
      row.push_back(vehicle(j, theta));
      total += row.back();
    }
    grid_bound_.push_back(std::move(row));
    grid_total_.push_back(total);
  }
}

double TeamCostBound::vehicle(size_t i, double theta) const {
  const Vehicle& v = vehicles_.at(i);
  double least = std::numeric_limits<double>::infinity();
  for (const CoordinationPiece& p : (*functions_)[i].pieces()) {
    if (p.tot_max < theta) continue;
    least = std::min(least, piece_minimum(p, std::max(theta, p.tot_min) - t0_, p.tot_max - t0_));
  }
  const double tau = std::max(0.0, theta - t0_);
  for (const Loop& g : v.loops) {
    const double needed = std::ceil((v.v_min * tau - g.length) / g.loop_length);
    const double n = std::max(static_cast<double>(g.offered + 1), needed);
    const double L = g.length + n * g.loop_length, E = g.exposure + n * g.loop_exposure;
    // Its time exposure is E_m tau / L_m for the count m flown at theta, at least E_n / v_max
    // (v <= v_max, E_m >= E_n) and at least rho tau (E_m / L_m >= rho, the lesser of E / L
    // and e / l).
    const double rho = std::min(g.exposure / g.length, g.loop_exposure / g.loop_length);
    least = std::min(least, v.w_L * L + v.w_T_v_ref * std::max(E / v.v_max, rho * tau));
  }
  return least;
}

double TeamCostBound::others(size_t i, double theta) const {
  if (grid_times_.empty() || theta < grid_times_.front()) {
    double sum = 0.0;  // before the grid (or no grid): exactly
    for (size_t j = 0; j < vehicles_.size(); ++j)
      if (j != i) sum += vehicle(j, theta);
    return sum;
  }
  const size_t g = static_cast<size_t>(std::upper_bound(grid_times_.begin(), grid_times_.end(), theta) -
                                       grid_times_.begin()) - 1;
  // The sum less vehicle i's own term; where a term is infinite (no piece can fly then) the
  // others' sum is infinite too unless it is i's own.
  if (std::isinf(grid_total_[g])) {
    double sum = 0.0;
    for (size_t j = 0; j < vehicles_.size(); ++j)
      if (j != i) sum += grid_bound_[g][j];
    return sum;
  }
  return grid_total_[g] - grid_bound_[g][i];
}

CoordinationFunction with_useful_loop_counts(const CoordinationFunction& f, size_t vehicle, const VehicleSpec& spec,
                                             const CostParameters& w, const TeamCostBound& bound, double team_cost,
                                             int max_pieces, bool* capped) {
  if (capped != nullptr) *capped = false;
  const double t0 = f.t0();
  const std::vector<LoopGroup> groups = loop_groups(f);
  std::vector<CoordinationPiece> pieces = f.pieces();
  const size_t cap = static_cast<size_t>(std::max(max_pieces, 0));
  // A relative slack so that rounding never drops the piece that reaches the incumbent.
  const double limit = team_cost + 1e-12 * std::abs(team_cost);
  for (const LoopGroup& g : groups) {
    for (int n = g.most->loops + 1;; ++n) {
      CoordinationPiece x = looped_piece(*g.base, spec, w, t0, *g.most->loop, n);
      const double lo = std::max(x.tot_min, bound.earliest_team_tot()), hi = x.tot_max;
      const double tau_max = hi - t0;
      const double at_left = x.a + x.b * (x.tot_min - t0) + x.c / (tau_max * tau_max) + bound.others(vehicle, lo);
      if (x.tot_min >= lo && !(at_left <= limit)) break;  // and so every later count
      if (!(lo <= hi)) continue;
      bool useful = false;
      constexpr int kSpans = 16;
      for (int k = 0; k < kSpans && !useful; ++k) {
        const double ta = lo + (hi - lo) * k / kSpans, tb = k + 1 == kSpans ? hi : lo + (hi - lo) * (k + 1) / kSpans;
        const double least = x.a + x.b * (ta - t0) + x.c / ((tb - t0) * (tb - t0)) + bound.others(vehicle, ta);
        useful = least <= limit;
      }
      if (!useful) continue;
      if (pieces.size() >= cap) {
        if (capped != nullptr) *capped = true;
        break;
      }
      pieces.push_back(std::move(x));
    }
  }
  return CoordinationFunction(f.vehicle(), t0, std::move(pieces));
}

}  // namespace cti
