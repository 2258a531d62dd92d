#include "core/network/consensus_agent.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cti {

namespace {
std::array<double, 6> values(const ConsensusEntry& e) { return {e.feasible, e.cost, e.feasible_after, e.a, e.b, e.c}; }
void add(ConsensusEntry& e, const std::array<double, 6>& d) {
  e.feasible += d[0], e.cost += d[1], e.feasible_after += d[2], e.a += d[3], e.b += d[4], e.c += d[5];
}
}  // namespace

ConsensusAgent::ConsensusAgent(AgentSetup setup) : s_(std::move(setup)) {
  own_breaks_ = local_breakpoints(s_.own);
  feasible_ = s_.own.feasible_set();
  heard_.assign(static_cast<size_t>(s_.team_size), false);
  heard_[static_cast<size_t>(s_.self)] = true;
  for (double t : own_breaks_)
    if (in_feasible(t)) est_[t] = local(t);
  if (s_.team_size == 1) {
    const double th = estimate_theta();
    adopt(std::isfinite(th) ? th : solve_held({s_.own}, s_.options), true);
  }
}

bool ConsensusAgent::in_feasible(double t) const {
  for (const Interval& i : feasible_)
    if (i.contains(t)) return true;
  return false;
}

ConsensusEntry ConsensusAgent::local(double t) const {
  ConsensusEntry e;
  e.time = t;
  const double phi = s_.own(t);
  e.feasible = std::isfinite(phi) ? 1.0 : 0.0;
  e.cost = std::isfinite(phi) ? phi : 0.0;
  // Its own cheapest piece is fixed until its own next breakpoint.
  const auto next = std::upper_bound(own_breaks_.begin(), own_breaks_.end(), t);
  const double after = next != own_breaks_.end() ? 0.5 * (t + *next) : t + 1.0;
  const int p = s_.own.active_piece(after);
  if (p >= 0) {
    const CoordinationPiece& q = s_.own.pieces()[static_cast<size_t>(p)];
    e.feasible_after = 1.0, e.a = q.a, e.b = q.b, e.c = q.c;
  }
  return e;
}

std::vector<Transmission> ConsensusAgent::send(int) {
  ConsensusMessage m;
  m.sender = s_.self;
  m.degree = static_cast<int>(s_.neighbours.size());
  m.heard = heard_;
  for (const Interval& i : feasible_) m.feasible.emplace_back(i.lo, i.hi);
  sent_.clear();
  for (const auto& [t, e] : est_) {
    m.entries.push_back(e);
    sent_.push_back(t);
  }
  if (s_.neighbours.empty()) return {};
  return {Transmission{s_.neighbours, std::make_shared<const std::vector<std::uint8_t>>(encode(m))}};
}

void ConsensusAgent::receive(int, const std::vector<Reception>& inbox) {
  const int d_self = static_cast<int>(s_.neighbours.size());
  std::map<double, std::array<double, 6>> delta;
  bool learnt = false;
  std::vector<ConsensusMessage> msgs;
  for (const Reception& r : inbox) msgs.push_back(decode_consensus(*r.bytes));
  // Who is out there, and the feasible-time estimate: intersect with every neighbour's.
  for (const ConsensusMessage& m : msgs) {
    if (m.heard.size() == heard_.size())
      for (size_t v = 0; v < heard_.size(); ++v)
        if (m.heard[v] && !heard_[v]) heard_[v] = true, learnt = true;
    std::vector<Interval> theirs;
    for (const auto& [lo, hi] : m.feasible) theirs.push_back({lo, hi});
    const std::vector<Interval> both = intersect(feasible_, theirs);
    if (!(both == feasible_)) feasible_ = both;
  }
  for (auto it = est_.begin(); it != est_.end();) it = in_feasible(it->first) ? std::next(it) : est_.erase(it);
  for (const ConsensusMessage& m : msgs) {
    const double w = 1.0 / (1.0 + std::max(d_self, m.degree));
    for (const ConsensusEntry& e : m.entries) {
      if (!in_feasible(e.time)) continue;
      auto it = est_.find(e.time);
      if (it == est_.end()) {
        est_[e.time] = local(e.time);
        learnt = true;
        continue;
      }
      if (!std::binary_search(sent_.begin(), sent_.end(), e.time)) continue;
      const std::array<double, 6> mine = values(it->second), theirs = values(e);
      std::array<double, 6>& d = delta.try_emplace(e.time, std::array<double, 6>{}).first->second;
      for (size_t k = 0; k < 6; ++k) d[k] += w * (theirs[k] - mine[k]);
    }
  }
  std::array<double, 6> moved{}, size{};
  for (auto& [t, e] : est_) {
    const auto d = delta.find(t);
    if (d != delta.end()) {
      add(e, d->second);
      for (size_t k = 0; k < 6; ++k) moved[k] = std::max(moved[k], std::abs(d->second[k]));
    }
    const std::array<double, 6> v = values(e);
    for (size_t k = 0; k < 6; ++k) size[k] = std::max(size[k], std::abs(v[k]));
  }
  bool still = !learnt;
  for (size_t k = 0; k < 6; ++k) still = still && moved[k] <= s_.options.consensus_tol * size[k];
  settled_ = still ? settled_ + 1 : 0;
  if (!adopted() && settled_ >= s_.options.consensus_settle_rounds) {
    const double th = estimate_theta();
    const bool everyone = std::count(heard_.begin(), heard_.end(), true) == s_.team_size;
    if (std::isfinite(th)) adopt(th, everyone);
    else adopt(solve_held({s_.own}, s_.options), false);  // no time they can all make
  }
}

double ConsensusAgent::estimate_theta() const {
  const double n = static_cast<double>(std::count(heard_.begin(), heard_.end(), true));
  const double enough = n - 0.5;
  const double t0 = s_.own.t0();
  double best_x = std::numeric_limits<double>::quiet_NaN();
  double best_f = std::numeric_limits<double>::infinity();
  auto consider = [&](double x, double f) {
    if (f < best_f || (f == best_f && x < best_x)) best_f = f, best_x = x;
  };
  for (auto it = est_.begin(); it != est_.end(); ++it) {
    const ConsensusEntry& e = it->second;
    if (n * e.feasible > enough) consider(it->first, n * e.cost);
    const auto next = std::next(it);
    if (next == est_.end() || !(n * e.feasible_after > enough)) continue;
    CoordinationPiece sum;
    sum.a = n * e.a, sum.b = n * e.b, sum.c = n * e.c;
    if (sum.c == 0.0 && sum.b >= 0.0) continue;  // increasing: its minimum is the left end, above
    const double x = minimise_convex_cell({&sum}, {t0}, it->first, next->first);
    consider(x, sum.cost(x, t0));
  }
  return best_x;
}

void ConsensusAgent::give_up() {
  const double th = estimate_theta();
  adopt(std::isfinite(th) ? th : solve_held({s_.own}, s_.options), false);
}

}  // namespace cti
