#pragma once
// Leader: the functions travel up the shortest-path tree to the leader (the first vehicle).
// Each round a vehicle sends its parent the functions it holds that the parent has not
// acknowledged, and acknowledges (with what it holds) to each child that sent it something
// in the last round, so a lost message is sent again. The leader, once it holds every
// function, solves for theta* (solve_held); theta* then goes down the tree, re-sent to each
// child until the child's acknowledgement arrives.
#include <map>
#include <set>

#include "core/network/agreement.hpp"
#include "core/network/held_functions.hpp"
#include "core/network/message_codec.hpp"

namespace cti {

class LeaderAgent : public AgreementAgent {
 public:
  explicit LeaderAgent(AgentSetup setup);
  std::vector<Transmission> send(int round) override;
  void receive(int round, const std::vector<Reception>& inbox) override;
  bool quiet() const override;
  void give_up() override;

 private:
  std::vector<int> unacknowledged() const;  // held functions the parent lacks
  std::vector<int> children_to_answer() const;
  GossipMessage message() const;  // what it holds, and theta once known
  void try_solve();

  AgentSetup s_;
  HeldFunctions held_;
  std::vector<bool> parent_holds_;
  bool parent_knows_theta_ = false;  // the parent heard our acknowledgement of theta
  bool ack_parent_ = false;          // theta came (again) from the parent: acknowledge it
  std::set<int> heard_from_;         // children that sent something last round
  std::set<int> children_with_theta_;
};

}  // namespace cti
