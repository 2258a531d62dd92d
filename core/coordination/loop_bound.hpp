#pragma once
// Which loop counts can still pay. Each path with a loiter loop is one exact piece per loop
// count n (length L + n l, exposure E + n e), so the model offers infinitely many pieces;
// this bound says which of them could still lower the team cost, so that offering those makes
// theta* and the team cost the optimum over every loop count.
//
// A bound for each vehicle j at any TOT theta and every later one, over every piece it could
// be offered: its offered pieces exactly (their least cost at or after theta), and for each
// loop g (path p of length L, exposure E, loop l, e, counts 1 .. N_g offered) the counts not
// offered. Such a count n flown at theta, tau = theta - t0, has L_n = L + n l >= v_min tau
// (it is feasible at theta) and n > N_g, and costs at least
// w_L L_n + w_T v_ref max(E_n / v_max, rho tau) (flying at v = L_n / tau <= v_max, E_n / L_n
// >= rho = min(E / L, e / l); c >= 0), which grows with n: at least its value at
// n_g(theta) = max(N_g + 1, ceil((v_min tau - L) / l)), which does not decrease in theta.
// LB_j(theta) is the least of these, and does not decrease in theta either.
//
// The test for one piece (vehicle i, path p, n loops), over the part of its interval where a
// team can meet at all (no earlier than the latest of the vehicles' earliest times), cut into
// sixteen spans: on a span [t_a, t_b] its cost is at least a_n + b_n tau_a + c_n / tau_b^2
// and the rest of the team's at least Sum_{j != i} LB_j(t_a). If on every span that exceeds a
// team cost C reached at some feasible time, no team with this piece costs less than C, so
// the piece cannot be optimal. The same sum at the interval's left end grows with n, so once
// it exceeds C no later count can pass. The bounds hold for every piece of the model, offered
// or not, so they stay valid while pieces are added.
#include <vector>

#include "core/coordination/coordination_function.hpp"

namespace cti {

class TeamCostBound {
 public:
  TeamCostBound(const std::vector<CoordinationFunction>& functions, const std::vector<VehicleSpec>& specs,
                const std::vector<CostParameters>& costs);
  // LB_i(theta) of vehicle i, and a lower bound on the others' sum (see grid_times_).
  // `functions` must outlive the bound.
  double vehicle(size_t i, double theta) const;
  double others(size_t i, double theta) const;
  // No team can meet before this: the latest of the vehicles' earliest times.
  double earliest_team_tot() const { return earliest_; }

 private:
  struct Loop {  // a path with a loop and the counts not offered (above `offered`)
    double length = 0.0, exposure = 0.0, loop_length = 0.0, loop_exposure = 0.0;
    int offered = 0;
  };
  struct Vehicle {
    double w_L = 0.0, w_T_v_ref = 0.0, v_min = 0.0, v_max = 0.0;
    std::vector<Loop> loops;
  };
  double t0_ = 0.0;
  double earliest_ = 0.0;
  std::vector<Vehicle> vehicles_;
  // For teams of 8 or more, LB_j at the times of a uniform grid, and their sum: others() reads
  // them at the last grid time at or before its theta, a lower bound because every LB_j does
  // not decrease (a query over every vehicle's pieces made large teams' plans minutes long).
  std::vector<double> grid_times_;
  std::vector<std::vector<double>> grid_bound_;  // [time][vehicle]
  std::vector<double> grid_total_;
  const std::vector<CoordinationFunction>* functions_ = nullptr;
};

// f with each of its loops flown more times: for every path and loop of f's extension pieces,
// the counts above the largest f has that pass the test above against `team_cost`, while f
// has at most `max_pieces` pieces. `capped` (optional) is set when that limit cut counts that
// could still pay.
CoordinationFunction with_useful_loop_counts(const CoordinationFunction& f, size_t vehicle, const VehicleSpec& spec,
                                             const CostParameters& cost, const TeamCostBound& bound, double team_cost,
                                             int max_pieces, bool* capped = nullptr);

}  // namespace cti
