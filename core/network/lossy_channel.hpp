#pragma once
// The network the agreement protocols run over, in synchronous rounds. In a round every
// vehicle transmits its messages one after another at its bandwidth; each transmission is
// heard by the neighbours it is addressed to (one transmission reaches several on a shared
// medium, and its bytes count once), each of whom loses it independently with the loss
// probability; it arrives its delay after its last byte left. A round lasts until the last
// transmission of the round has arrived (or could have: lost ones count too, a receiver
// cannot tell), so the next round sees every message of this one that got through.
// Every draw comes from one seeded generator in a fixed order: the same seed, the same losses.
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "core/model/scenario.hpp"
#include "core/network/communication_graph.hpp"

namespace cti {

using MessageBytes = std::shared_ptr<const std::vector<std::uint8_t>>;

struct Transmission {
  std::vector<int> to;  // neighbours addressed, each at most once
  MessageBytes bytes;
};

struct Reception {
  int from = -1;
  MessageBytes bytes;
};

struct ChannelTotals {
  int rounds = 0;
  long long transmissions = 0;
  long long receptions = 0;  // transmission x receiver pairs that got through
  long long losses = 0;      // ... and that were lost
  std::size_t bytes = 0;     // transmitted, each transmission once
  double time_s = 0.0;       // the rounds' durations, summed
};

class LossyChannel {
 public:
  LossyChannel(const CommunicationGraph& graph, const NetworkOptions& options, std::uint64_t seed);

  // One round: outbox[i] is vehicle i's transmissions. Returns each vehicle's receptions, in
  // the order of the senders. Throws std::invalid_argument for a receiver that is not a
  // neighbour of its sender (a protocol's bug, not an outcome).
  std::vector<std::vector<Reception>> round(const std::vector<std::vector<Transmission>>& outbox);
  // The duration of a round in which nothing is sent: a vehicle waits the longest delay for
  // a message that may still come.
  double idle_round_s() const { return options_.random_delay() ? options_.delay_max_s : options_.delay_s; }
  // Counts an idle round.
  void idle_round();

  const ChannelTotals& totals() const { return totals_; }

 private:
  double uniform01();
  const CommunicationGraph& graph_;
  NetworkOptions options_;
  std::mt19937_64 rng_;
  ChannelTotals totals_;
};

// The seed of one planning's draws: network.seed, simulation.seed and the planning time.
std::uint64_t network_seed(const Scenario& s, double planning_time);

}  // namespace cti
