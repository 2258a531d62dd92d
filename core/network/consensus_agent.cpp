#include "core/network/consensus_agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cti {

ConsensusAgent::ConsensusAgent(AgentSetup setup) : s_(std::move(setup)) {
  own_breaks_ = local_breakpoints(s_.own);
  feasible_ = s_.own.feasible_set();
  heard_.assign(static_cast<size_t>(s_.team_size), false);
  heard_[static_cast<size_t>(s_.self)] = true;
  for (double t : own_breaks_)
    if (in_feasible(t)) {
      Time& x = times_[t];
      x.mass = local(t);
      for (size_t k = 0; k < 6; ++k) x.estimate[k] = x.at_window[k] = x.mass[k];
    }
  if (s_.team_size == 1) adopt(or_own(estimate_theta()), true);
}

bool ConsensusAgent::in_feasible(double t) const {
  for (const Interval& i : feasible_)
    if (i.contains(t)) return true;
  return false;
}

ConsensusAgent::Mass ConsensusAgent::local(double t) const {
  Mass m{};
  const double phi = s_.own(t);
  m[0] = std::isfinite(phi) ? 1.0 : 0.0;
  m[1] = std::isfinite(phi) ? phi : 0.0;
  // Its own cheapest piece is fixed until its own next breakpoint.
  const auto next = std::upper_bound(own_breaks_.begin(), own_breaks_.end(), t);
  const double after = next != own_breaks_.end() ? 0.5 * (t + *next) : t + 1.0;
  const int p = s_.own.active_piece(after);
  if (p >= 0) {
    const CoordinationPiece& q = s_.own.pieces()[static_cast<size_t>(p)];
    m[2] = 1.0, m[3] = q.a, m[4] = q.b, m[5] = q.c;
  }
  m[6] = 1.0;
  return m;
}

std::vector<Transmission> ConsensusAgent::send(int) {
  if (s_.neighbours.empty()) return {};
  const double keep = 1.0 / (1.0 + static_cast<double>(s_.neighbours.size()));
  ConsensusMessage m;
  m.sender = s_.self;
  m.heard = heard_;
  for (const Interval& i : feasible_) m.feasible.emplace_back(i.lo, i.hi);
  for (auto& [t, x] : times_) {
    for (size_t k = 0; k < 7; ++k) {
      const double share = x.mass[k] * keep;
      x.sent[k] += share;  // each of the d neighbours adds one share
      x.mass[k] = share;
    }
    const Mass& r = x.sent;
    m.entries.push_back({t, r[0], r[1], r[2], r[3], r[4], r[5], r[6]});
  }
  return {Transmission{s_.neighbours, std::make_shared<const std::vector<std::uint8_t>>(encode(m))}};
}

void ConsensusAgent::receive(int, const std::vector<Reception>& inbox) {
  bool learnt = false;
  std::vector<ConsensusMessage> msgs;
  for (const Reception& r : inbox) msgs.push_back(decode_consensus(*r.bytes));
  // Who is out there, and when they can all arrive.
  for (const ConsensusMessage& m : msgs) {
    if (m.heard.size() == heard_.size())
      for (size_t v = 0; v < heard_.size(); ++v)
        if (m.heard[v] && !heard_[v]) heard_[v] = true, learnt = true;
    std::vector<Interval> theirs;
    for (const auto& [lo, hi] : m.feasible) theirs.push_back({lo, hi});
    feasible_ = intersect(feasible_, theirs);
  }
  // Times outside it cannot be theta*: their mass no longer matters.
  for (auto it = times_.begin(); it != times_.end();) it = in_feasible(it->first) ? std::next(it) : times_.erase(it);
  for (size_t k = 0; k < msgs.size(); ++k) {
    const int from = inbox[k].from;
    for (const ConsensusEntry& e : msgs[k].entries) {
      if (!in_feasible(e.time)) continue;
      auto it = times_.find(e.time);
      if (it == times_.end()) {
        it = times_.emplace(e.time, Time{}).first;
        it->second.mass = local(e.time);
        learnt = true;
      }
      Time& x = it->second;
      const Mass sums{e.feasible, e.cost, e.feasible_after, e.a, e.b, e.c, e.weight};
      Mass& before = x.got[from];  // zeros the first time
      // Its shares since the last of its messages that arrived.
      for (size_t c = 0; c < 7; ++c) x.mass[c] += sums[c] - before[c];
      before = sums;
    }
  }
  for (auto& [t, x] : times_)
    if (x.mass[6] > 0.0)
      for (size_t c = 0; c < 6; ++c) x.estimate[c] = x.mass[c] / x.mass[6];
  // Convergence is judged over windows that end once every neighbour has been heard from
  // since the last one (mass a lost message held back has then arrived): estimates that moved
  // by less than the tolerance over such a window, with nothing new heard of, count.
  for (const Reception& r : inbox) window_heard_.insert(r.from);
  window_learnt_ = window_learnt_ || learnt;
  rounds_since_learnt_ = learnt ? 0 : rounds_since_learnt_ + 1;
  if (window_heard_.size() < s_.neighbours.size()) return;
  std::array<double, 6> moved{}, size{};
  for (auto& [t, x] : times_) {
    for (size_t c = 0; c < 6; ++c) {
      moved[c] = std::max(moved[c], std::abs(x.estimate[c] - x.at_window[c]));
      size[c] = std::max(size[c], std::abs(x.estimate[c]));
    }
    x.at_window = x.estimate;
  }
  bool still = !window_learnt_;
  for (size_t c = 0; c < 6; ++c) still = still && moved[c] <= s_.options.consensus_tol * size[c];
  settled_ = still ? settled_ + 1 : 0;
  window_heard_.clear();
  window_learnt_ = false;
  if (!adopted() && settled_ >= s_.options.consensus_settle_rounds && rounds_since_learnt_ >= s_.diameter) {
    const double th = estimate_theta();
    const bool everyone = std::count(heard_.begin(), heard_.end(), true) == s_.team_size;
    adopt(or_own(th), everyone && std::isfinite(th));  // no time they can all make: not agreed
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
  for (auto it = times_.begin(); it != times_.end(); ++it) {
    const std::array<double, 6>& e = it->second.estimate;
    if (n * e[0] > enough) consider(it->first, n * e[1]);
    const auto next = std::next(it);
    if (next == times_.end() || !(n * e[2] > enough)) continue;
    CoordinationPiece sum;
    sum.a = n * e[3], sum.b = n * e[4], sum.c = n * e[5];
    if (sum.c == 0.0 && sum.b >= 0.0) continue;  // increasing: its minimum is the left end, above
    const double x = minimise_convex_cell({&sum}, {t0}, it->first, next->first);
    consider(x, sum.cost(x, t0));
  }
  return best_x;
}

double ConsensusAgent::or_own(double theta) const {
  return std::isfinite(theta) ? theta : solve_held({s_.own}, s_.options);
}

void ConsensusAgent::give_up() { adopt(or_own(estimate_theta()), false); }

}  // namespace cti
