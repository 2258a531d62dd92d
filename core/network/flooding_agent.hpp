#pragma once
// Flooding: each round a vehicle sends one message to all its neighbours when it has
// something to say: the functions it holds that a neighbour lacks (by that neighbour's last
// message), and what it holds itself, so that they stop sending it what it has. A neighbour
// whose report of what it holds was lost is sent the functions again; it answers with what it
// holds. A vehicle that holds every function solves for theta* (solve_held) and adopts it.
#include <map>

#include "core/network/agreement.hpp"
#include "core/network/held_functions.hpp"

namespace cti {

class FloodingAgent : public AgreementAgent {
 public:
  explicit FloodingAgent(AgentSetup setup);
  std::vector<Transmission> send(int round) override;
  void receive(int round, const std::vector<Reception>& inbox) override;
  bool quiet() const override;
  void give_up() override;

 private:
  std::vector<int> offer() const;  // vehicles whose function some neighbour lacks
  void try_solve();

  AgentSetup s_;
  HeldFunctions held_;
  std::map<int, std::vector<bool>> neighbour_holds_;
  bool grew_ = true;       // holds more than its last message said
  bool repeated_ = false;  // was sent a function it held: its report was lost
};

}  // namespace cti
