#pragma once
// Consensus: no coordination function leaves its vehicle. theta* lies at one of the times in
// the union of the vehicles' local_breakpoints (w_F = 0), or inside a cell between two of them
// where every phi_i is one fixed piece (w_F > 0). Given, at each such time t, the team's sums
// of (can arrive at t, phi_i(t), can arrive just after t, a_i, b_i, c_i of the piece in force
// after t), the exact method's choice follows (the sums of a, b, c are one piece whose convex
// minimum minimise_convex_cell finds). Each vehicle estimates those sums by average consensus:
//  - a message carries the sender's feasible-time estimate (the intersection of the feasible
//    sets it has heard of: a min/max consensus, exact after as many rounds as the graph is
//    wide) and its current averages at every time it knows inside that estimate;
//  - a time learnt from a neighbour is added with the vehicle's own values there;
//  - each round x_i += sum_j w_ij (x_j - x_i) over the neighbours j whose message arrived
//    and carried the time, when the vehicle's own message carried it too (so that each pair
//    exchanges symmetrically), with Metropolis weights w_ij = 1 / (1 + max(d_i, d_j)): on a
//    connected graph without loss the averages converge to the team's (one round on a
//    complete graph); a lost message makes the pair's exchange one-sided and biases them;
//  - a message also says which vehicles the sender has heard of (an OR consensus): averages
//    converge to the means over the vehicles a vehicle can reach, m of them, so sums are
//    m x the averages, and a time counts as one they can all make when m x its feasibility
//    average exceeds m - 1/2;
//  - stopping rule: a vehicle adopts the theta its estimate gives once, in each of
//    consensus_settle_rounds rounds in a row, no new time or vehicle was heard of and no
//    estimate moved by more than consensus_tol of the largest estimate of its kind. It has
//    agreed when it has heard of the whole team; otherwise (a split team) its theta is its
//    group's.
#include <map>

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

  // theta from the current estimates; NaN when no time looks feasible to the whole team.
  double estimate_theta() const;

 private:
  ConsensusEntry local(double t) const;  // this vehicle's own values at t
  bool in_feasible(double t) const;

  AgentSetup s_;
  std::vector<double> own_breaks_;
  std::vector<Interval> feasible_;  // estimate of the team-feasible set
  std::map<double, ConsensusEntry> est_;
  std::vector<double> sent_;        // times in this round's message
  std::vector<bool> heard_;         // vehicles heard of, itself included
  int settled_ = 0;
};

}  // namespace cti
