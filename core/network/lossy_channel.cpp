#include "core/network/lossy_channel.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace cti {

LossyChannel::LossyChannel(const CommunicationGraph& graph, const NetworkOptions& options, std::uint64_t seed)
    : graph_(graph), options_(options), rng_(seed) {}

// 53 random bits: portable, unlike std::uniform_real_distribution.
double LossyChannel::uniform01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

std::vector<std::vector<Reception>> LossyChannel::round(const std::vector<std::vector<Transmission>>& outbox) {
  const int n = graph_.size();
  if (static_cast<int>(outbox.size()) != n) throw std::invalid_argument("LossyChannel::round: one outbox per vehicle");
  std::vector<std::vector<Reception>> inbox(static_cast<size_t>(n));
  double duration = 0.0;
  bool any = false;
  for (int from = 0; from < n; ++from) {
    double sent_s = 0.0;  // this sender's transmissions go out one after another
    for (const Transmission& t : outbox[static_cast<size_t>(from)]) {
      if (!t.bytes) throw std::invalid_argument("LossyChannel::round: a transmission without bytes");
      any = true;
      ++totals_.transmissions;
      totals_.bytes += t.bytes->size();
      if (options_.bandwidth > 0.0) sent_s += static_cast<double>(t.bytes->size()) / options_.bandwidth;
      const double delay = options_.random_delay()
                               ? options_.delay_s + (options_.delay_max_s - options_.delay_s) * uniform01()
                               : options_.delay_s;
      duration = std::max(duration, sent_s + delay);
      for (int to : t.to) {
        if (!graph_.linked(from, to))
          throw std::invalid_argument("LossyChannel::round: vehicle " + std::to_string(from) +
                                      " addressed vehicle " + std::to_string(to) + ", which is not its neighbour");
        // Drawn even when loss is 0, so that the draws do not depend on it.
        const bool lost = uniform01() < options_.loss;
        if (lost) {
          ++totals_.losses;
        } else {
          ++totals_.receptions;
          inbox[static_cast<size_t>(to)].push_back({from, t.bytes});
        }
      }
    }
  }
  ++totals_.rounds;
  totals_.time_s += any ? duration : idle_round_s();
  return inbox;
}

void LossyChannel::idle_round() {
  ++totals_.rounds;
  totals_.time_s += idle_round_s();
}

namespace {
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t network_seed(const Scenario& s, double planning_time) {
  std::uint64_t t = 0;
  std::memcpy(&t, &planning_time, sizeof t);
  return splitmix(splitmix(splitmix(s.network.seed) ^ s.simulation.seed) ^ t);
}

}  // namespace cti
