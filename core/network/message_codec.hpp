#pragma once
// The bytes the agreement protocols send. Every message is encoded here and decoded by its
// receiver: what a vehicle knows of another is only what these bytes carried.
#include <cstdint>
#include <vector>

#include "core/coordination/coordination_function.hpp"

namespace cti {

// The message a vehicle sends in the decoupled method: its index, t0 and the pieces' five
// numbers. decode() gives the pieces back with their local fields empty; it throws
// std::invalid_argument for bytes that are not such a message.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f);
CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes);

// Leader and flooding: what the sender holds, the functions it passes on, and the TOT once
// it is known.
struct GossipMessage {
  int sender = -1;
  std::vector<bool> holds;  // per vehicle: the sender holds its coordination function
  bool has_theta = false;
  double theta = 0.0;
  std::vector<std::vector<std::uint8_t>> functions;  // encode_coordination_function's bytes
};

// Consensus: at each time the sender knows of, its running sums of the mass it has sent
// (push-sum over running sums: a receiver adds what grew since the last message it got, so a
// lost message delays mass and loses none).
struct ConsensusEntry {
  double time = 0.0;
  // Of: 1 if the vehicle can arrive at `time`; its phi there (0 if it cannot); 1 if it can
  // arrive just after `time`; a, b, c of its cheapest piece there; and the weight (1 per
  // vehicle), whose ratio to the others gives the averages.
  double feasible = 0.0, cost = 0.0, feasible_after = 0.0, a = 0.0, b = 0.0, c = 0.0, weight = 0.0;
};

struct ConsensusMessage {
  int sender = -1;
  std::vector<bool> heard;  // per vehicle: the sender has heard of it, directly or not
  // The times all the vehicles the sender has heard of can make: the intersection of their
  // feasible sets, as far as it knows; sorted intervals.
  std::vector<std::pair<double, double>> feasible;
  std::vector<ConsensusEntry> entries;  // sorted by time, inside `feasible`
};

std::vector<std::uint8_t> encode(const GossipMessage& m);
std::vector<std::uint8_t> encode(const ConsensusMessage& m);
// Throw std::invalid_argument for bytes that are not such a message.
GossipMessage decode_gossip(const std::vector<std::uint8_t>& bytes);
ConsensusMessage decode_consensus(const std::vector<std::uint8_t>& bytes);

}  // namespace cti
