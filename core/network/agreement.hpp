#pragma once
// Agreement on the team's TOT over an imperfect network. Each vehicle is an agent that knows
// only its own coordination function, its links (the communication graph is configured into
// every vehicle) and the messages it has received; the protocols differ in what they send:
//   leader     the functions are gathered at the leader (the first vehicle) along the
//              shortest-path tree, relayed hop by hop and acknowledged; the leader solves for
//              theta* and sends it back down the tree;
//   flooding   every vehicle passes on every function it holds to the neighbours that (by
//              their last message) lack it, until it holds all; then it solves for theta*
//              itself;
//   consensus  no function leaves its vehicle: neighbours average the team's cost terms at
//              the times where theta* can lie (push-sum over running sums, exact despite
//              loss; consensus_agent.hpp), and each vehicle picks theta from its estimate.
// A vehicle that has not agreed when the round limit comes plans with what it knows (the
// functions it holds; consensus: its estimate, else its own function alone).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/coordination/team_tot.hpp"
#include "core/network/communication_graph.hpp"
#include "core/network/lossy_channel.hpp"

namespace cti {

enum class AgreementProtocol { Leader, Flooding, Consensus };
const char* to_string(AgreementProtocol p);
// The protocol to_string names; nullopt for any other text.
std::optional<AgreementProtocol> agreement_protocol_from(const std::string& name);

struct AgreementOptions {
  int max_rounds = 200;
  TotMethod method = TotMethod::Exact;
  ScalarMinimizerOptions nlopt;
  // Consensus stops at a vehicle once its estimates moved by less than `consensus_tol`
  // (relative to their size) over each of `consensus_settle_rounds` windows in a row (a
  // window ends when every neighbour has been heard from), with nothing new heard of
  // (consensus_agent.hpp has the whole rule).
  double consensus_tol = 1e-9;
  int consensus_settle_rounds = 5;
};

// What an agent starts from.
struct AgentSetup {
  int self = -1;
  int team_size = 0;
  std::vector<int> neighbours;
  CoordinationFunction own;  // decoded from its own message, as the others will see it
  std::vector<std::uint8_t> own_message;  // encode_coordination_function(own)
  int leader = 0;
  int parent = -1;            // next hop towards the leader (-1: the leader, or out of reach)
  std::vector<int> children;  // neighbours whose next hop is this vehicle
  int diameter = 0;           // hops across the widest part of its group of the graph
  AgreementOptions options;
};

class AgreementAgent {
 public:
  virtual ~AgreementAgent() = default;
  virtual std::vector<Transmission> send(int round) = 0;
  virtual void receive(int round, const std::vector<Reception>& inbox) = 0;
  // Nothing left to send unless something arrives.
  virtual bool quiet() const = 0;
  // The round limit came without agreement: plan with what it knows.
  virtual void give_up() = 0;

  bool adopted() const { return adopted_; }
  bool agreed() const { return agreed_; }  // adopted by the protocol, not by give_up
  double theta() const { return theta_; }

 protected:
  void adopt(double theta, bool agreed) {
    adopted_ = true;
    agreed_ = agreed;
    theta_ = theta;
  }

 private:
  bool adopted_ = false, agreed_ = false;
  double theta_ = 0.0;
};

std::unique_ptr<AgreementAgent> make_agent(AgreementProtocol protocol, AgentSetup setup);

// theta* of the functions a vehicle holds (at least its own), as the centralized solve finds
// it: solve_team_tot over them in vehicle order.
double solve_held(const std::vector<CoordinationFunction>& held, const AgreementOptions& o);

struct AgreementReport {
  AgreementProtocol protocol = AgreementProtocol::Flooding;
  int rounds = 0;                 // until the last vehicle adopted its TOT
  long long messages = 0;         // transmissions
  long long receptions = 0, losses = 0;
  std::size_t bytes = 0;
  double agreement_s = 0.0;       // network time until the last vehicle adopted its TOT
  double disagreement_s = 0.0;    // max - min of the adopted TOTs
  // Every vehicle flies to one TOT: they adopted the same and each can make it (set by the
  // planner that flies them).
  bool common_tot = true;
  int components = 1;             // connected groups of the communication graph
  std::string groups;             // "{A, B} | {C}" when components > 1
  // Vehicles that planned with what they knew: the round limit came first, or (consensus) no
  // time looked feasible to the whole team when their estimates settled.
  int unagreed = 0;
  std::vector<double> theta;      // adopted TOT, per vehicle
  std::vector<bool> agreed;       // per vehicle
  std::vector<double> adopted_s;  // network time at which each adopted, s after planning
  std::vector<int> adopted_round;
};

// One agent's view of a run, for replaying it: what it sent and received, round by round.
struct AgentTranscript {
  std::vector<std::vector<Transmission>> sent;
  std::vector<std::vector<Reception>> received;
};

// Runs the protocol until every vehicle has adopted a TOT (or the round limit) over a channel
// seeded with `seed`. `functions` are the vehicles' own (index order = graph order). With
// `transcripts`, each agent's messages are kept.
AgreementReport run_agreement(AgreementProtocol protocol, const AgreementOptions& options,
                              const std::vector<CoordinationFunction>& functions, const CommunicationGraph& graph,
                              const NetworkOptions& network, std::uint64_t seed,
                              const std::vector<std::string>& names = {},
                              std::vector<AgentTranscript>* transcripts = nullptr);

// The setups run_agreement gives its agents (a replay starts from them).
std::vector<AgentSetup> agent_setups(const AgreementOptions& options, const std::vector<CoordinationFunction>& functions,
                                     const CommunicationGraph& graph);

}  // namespace cti
