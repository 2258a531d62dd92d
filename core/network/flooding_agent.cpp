#include "core/network/flooding_agent.hpp"

#include "core/network/message_codec.hpp"

namespace cti {

FloodingAgent::FloodingAgent(AgentSetup setup) : s_(std::move(setup)), held_(s_.own, s_.own_message, s_.team_size) {
  for (int j : s_.neighbours) {
    std::vector<bool> h(static_cast<size_t>(s_.team_size), false);
    h[static_cast<size_t>(j)] = true;  // a neighbour holds its own
    neighbour_holds_[j] = std::move(h);
  }
  try_solve();
}

std::vector<int> FloodingAgent::offer() const {
  std::vector<int> out;
  for (int v : held_.vehicles())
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
  m.holds = held_.mask();
  for (int v : o) m.functions.push_back(held_.bytes(v));
  grew_ = repeated_ = false;
  return {Transmission{s_.neighbours, std::make_shared<const std::vector<std::uint8_t>>(encode(m))}};
}

void FloodingAgent::receive(int, const std::vector<Reception>& inbox) {
  for (const Reception& r : inbox) {
    const GossipMessage m = decode_gossip(*r.bytes);
    if (m.holds.size() == static_cast<size_t>(s_.team_size)) neighbour_holds_[r.from] = m.holds;
    for (const auto& bytes : m.functions) (held_.add(bytes) ? grew_ : repeated_) = true;
  }
  try_solve();
}

bool FloodingAgent::quiet() const { return offer().empty() && !grew_ && !repeated_; }

void FloodingAgent::try_solve() {
  if (!adopted() && held_.all()) adopt(held_.solve(s_.options), true);
}

void FloodingAgent::give_up() { adopt(held_.solve(s_.options), false); }

}  // namespace cti
