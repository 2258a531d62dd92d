#pragma once
// Consensus: no coordination function leaves its vehicle. theta* lies at one of the times in
// the union of the vehicles' local_breakpoints (w_F = 0), or inside a cell between two of them
// where every phi_i is one fixed piece (w_F > 0). Given, at each such time t, the team's sums
// of (can arrive at t, phi_i(t), can arrive just after t, a_i, b_i, c_i of the piece in force
// after t), the exact method's choice follows (the sums of a, b, c are one piece whose convex
// minimum minimise_convex_cell finds). Each vehicle estimates those sums:
//  - a message carries what the sender has heard of (the vehicles, an OR consensus; the
//    intersection of their feasible sets, a min/max consensus, exact after as many rounds as
//    the graph is wide) and its running sums at every time it knows inside that set;
//  - a time learnt from a neighbour is added with the vehicle's own values there, weight 1;
//  - averaging is push-sum over running sums (Hadjicostis, Dominguez-Garcia and Vaidya,
//    2016): each round a vehicle keeps 1 / (1 + d) of its mass (values and weight) and adds
//    the rest, d / (1 + d), to the running sums it broadcasts to its d neighbours; a receiver
//    adds to its mass what a neighbour's sums grew by since the last message it got from it.
//    A lost message only delays mass, so the ratio value / weight converges to the mean over
//    the vehicles a vehicle can reach, m of them, loss or not (one exchange on a complete
//    graph); sums are m x the means, and a time counts as one they can all make when
//    m x its feasibility mean exceeds m - 1/2;
//  - stopping rule: rounds are grouped into windows, each ending once every neighbour has
//    been heard from since the last (so mass that lost messages held back has arrived); a
//    vehicle adopts the theta its estimate gives once, over each of consensus_settle_rounds
//    windows in a row, no new time or vehicle was heard of and no estimate moved by more
//    than consensus_tol of the largest estimate of its kind, and at least as many rounds as
//    its group of the graph is wide (the graph is configured into every vehicle) have passed
//    since it last heard of anything new. Without loss a window is a round. It has
//    agreed when it has heard of the whole team; otherwise (a split team) its theta is its
//    group's.
#include <array>
#include <map>
#include <set>

#include "core/network/agreement.hpp"
#include "core/network/message_codec.hpp"

namespace cti {

class ConsensusAgent : public AgreementAgent {
 public:
  explicit ConsensusAgent(AgentSetup setup);
  std::vector<Transmission> send(int round) override;
  void receive(int round, const std::vector<Reception>& inbox) override;
  bool quiet() const override { return adopted(); }
  void give_up() override;

 private:
  // theta from the current estimates; NaN when no time looks feasible to all it has heard of.
  double estimate_theta() const;
  // theta when it is finite; otherwise the best time for this vehicle alone.
  double or_own(double theta) const;
  using Mass = std::array<double, 7>;  // feasible, cost, feasible_after, a, b, c, weight
  struct Time {
    Mass mass{};                  // this vehicle's share
    Mass sent{};                  // running sums it has broadcast
    std::map<int, Mass> got;      // each neighbour's running sums, as last received
    std::array<double, 6> estimate{};   // mass / weight
    std::array<double, 6> at_window{};  // the estimate when the last window ended
  };
  Mass local(double t) const;  // this vehicle's own values at t, weight 1
  bool in_feasible(double t) const;

  AgentSetup s_;
  std::vector<double> own_breaks_;
  std::vector<Interval> feasible_;  // estimate of the set of times all can make
  std::vector<bool> heard_;         // vehicles heard of, itself included
  std::map<double, Time> times_;
  int settled_ = 0;                 // windows in a row without movement
  std::set<int> window_heard_;      // neighbours heard from in this window
  bool window_learnt_ = false;      // a time or vehicle first heard of in this window
  int rounds_since_learnt_ = 0;
};

}  // namespace cti
