#include "core/network/flooding_agent.hpp"

#include "core/network/message_codec.hpp"

namespace cti {

FloodingAgent::FloodingAgent(AgentSetup setup) : s_(std::move(setup)) {
  held_bytes_[s_.self] = s_.own_message;
  held_[s_.self] = s_.own;
  for (int j : s_.neighbours) {
    std::vector<bool> h(static_cast<size_t>(s_.team_size), false);
    h[static_cast<size_t>(j)] = true;  // a neighbour holds its own
    neighbour_holds_[j] = std::move(h);
  }
  try_solve();
}

std::vector<int> FloodingAgent::offer() const {
  std::vector<int> out;
  for (const auto& [v, bytes] : held_bytes_)
    for (const auto& [j, h] : neighbour_holds_)
      if (!h[static_cast<size_t>(v)]) {
        out.push_back(v);
        break;
      }
  return out;
}

std::vector<Transmission> FloodingAgent::send(int) {
  const std::vector<int> o = offer();
  if (s_.neighbours.empty() || (o.empty() && !grew_ && !repeated_)) return {};
  GossipMessage m;
  m.sender = s_.self;
  m.holds.assign(static_cast<size_t>(s_.team_size), false);
  for (const auto& [v, f] : held_) m.holds[static_cast<size_t>(v)] = true;
  for (int v : o) m.functions.push_back(held_bytes_.at(v));
  grew_ = repeated_ = false;
  return {Transmission{s_.neighbours, std::make_shared<const std::vector<std::uint8_t>>(encode(m))}};
}

void FloodingAgent::receive(int, const std::vector<Reception>& inbox) {
  for (const Reception& r : inbox) {
    const GossipMessage m = decode_gossip(*r.bytes);
    if (m.holds.size() == static_cast<size_t>(s_.team_size)) neighbour_holds_[r.from] = m.holds;
    for (const auto& bytes : m.functions) {
      CoordinationFunction f = decode_coordination_function(bytes);
      const int v = f.vehicle();
      if (v < 0 || v >= s_.team_size) continue;
      if (held_.count(v)) {
        repeated_ = true;
        continue;
      }
      held_bytes_[v] = bytes;
      held_[v] = std::move(f);
      grew_ = true;
    }
  }
  try_solve();
}

bool FloodingAgent::quiet() const { return offer().empty() && !grew_ && !repeated_; }

void FloodingAgent::try_solve() {
  if (adopted() || held_.size() != static_cast<size_t>(s_.team_size)) return;
  std::vector<CoordinationFunction> all;
  for (const auto& [v, f] : held_) all.push_back(f);
  adopt(solve_held(all, s_.options), true);
}

void FloodingAgent::give_up() {
  std::vector<CoordinationFunction> some;
  for (const auto& [v, f] : held_) some.push_back(f);
  adopt(solve_held(some, s_.options), false);
}

}  // namespace cti
