#include "core/network/leader_agent.hpp"

#include <algorithm>

#include "core/network/message_codec.hpp"

namespace cti {

LeaderAgent::LeaderAgent(AgentSetup setup) : s_(std::move(setup)), held_(s_.own, s_.own_message, s_.team_size) {
  parent_holds_.assign(static_cast<size_t>(s_.team_size), false);
  if (s_.parent >= 0) parent_holds_[static_cast<size_t>(s_.parent)] = true;
  try_solve();
}

std::vector<int> LeaderAgent::unacknowledged() const {
  std::vector<int> out;
  if (s_.parent < 0 || adopted()) return out;  // with theta known, gathering is over
  for (int v : held_.vehicles())
    if (!parent_holds_[static_cast<size_t>(v)]) out.push_back(v);
  return out;
}

std::vector<int> LeaderAgent::children_to_answer() const {
  std::vector<int> out;
  for (int c : s_.children)
    if (heard_from_.count(c) || (adopted() && !children_with_theta_.count(c))) out.push_back(c);
  return out;
}

GossipMessage LeaderAgent::message() const {
  GossipMessage m;
  m.sender = s_.self;
  m.holds = held_.mask();
  m.has_theta = adopted();
  m.theta = adopted() ? theta() : 0.0;
  return m;
}

std::vector<Transmission> LeaderAgent::send(int) {
  std::vector<Transmission> out;
  const std::vector<int> up = unacknowledged();
  if (s_.parent >= 0 && (!up.empty() || ack_parent_)) {
    GossipMessage m = message();
    for (int v : up) m.functions.push_back(held_.bytes(v));
    out.push_back({{s_.parent}, std::make_shared<const std::vector<std::uint8_t>>(encode(m))});
    ack_parent_ = false;
  }
  const std::vector<int> down = children_to_answer();
  if (!down.empty()) out.push_back({down, std::make_shared<const std::vector<std::uint8_t>>(encode(message()))});
  heard_from_.clear();
  return out;
}

void LeaderAgent::receive(int, const std::vector<Reception>& inbox) {
  for (const Reception& r : inbox) {
    const GossipMessage m = decode_gossip(*r.bytes);
    if (r.from == s_.parent) {
      if (m.holds.size() == parent_holds_.size()) parent_holds_ = m.holds;
      if (m.has_theta) {
        if (!adopted()) adopt(m.theta, true);
        ack_parent_ = true;
      }
      continue;
    }
    if (std::find(s_.children.begin(), s_.children.end(), r.from) == s_.children.end()) continue;
    heard_from_.insert(r.from);
    if (m.has_theta) children_with_theta_.insert(r.from);
    for (const auto& bytes : m.functions) held_.add(bytes);
  }
  // A child that has theta and sent nothing new needs no answer.
  for (auto it = heard_from_.begin(); it != heard_from_.end();)
    it = children_with_theta_.count(*it) ? heard_from_.erase(it) : std::next(it);
  try_solve();
}

bool LeaderAgent::quiet() const { return unacknowledged().empty() && !ack_parent_ && children_to_answer().empty(); }

void LeaderAgent::try_solve() {
  if (!adopted() && s_.self == s_.leader && held_.all()) adopt(held_.solve(s_.options), true);
}

void LeaderAgent::give_up() { adopt(held_.solve(s_.options), false); }

}  // namespace cti
