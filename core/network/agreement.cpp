#include "core/network/message_codec.hpp"
#include "core/network/agreement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/network/consensus_agent.hpp"
#include "core/network/flooding_agent.hpp"
#include "core/network/leader_agent.hpp"

namespace cti {

const char* to_string(AgreementProtocol p) {
  switch (p) {
    case AgreementProtocol::Leader: return "leader";
    case AgreementProtocol::Flooding: return "flooding";
    case AgreementProtocol::Consensus: return "consensus";
  }
  return "flooding";
}

std::optional<AgreementProtocol> agreement_protocol_from(const std::string& name) {
  for (AgreementProtocol p : {AgreementProtocol::Leader, AgreementProtocol::Flooding, AgreementProtocol::Consensus})
    if (name == to_string(p)) return p;
  return std::nullopt;
}

std::unique_ptr<AgreementAgent> make_agent(AgreementProtocol protocol, AgentSetup setup) {
  switch (protocol) {
    case AgreementProtocol::Leader: return std::make_unique<LeaderAgent>(std::move(setup));
    case AgreementProtocol::Flooding: return std::make_unique<FloodingAgent>(std::move(setup));
    case AgreementProtocol::Consensus: return std::make_unique<ConsensusAgent>(std::move(setup));
  }
  throw std::invalid_argument("unknown agreement protocol");
}

double solve_held(const std::vector<CoordinationFunction>& held, const AgreementOptions& o) {
  std::vector<CoordinationFunction> sorted = held;
  std::sort(sorted.begin(), sorted.end(),
            [](const CoordinationFunction& a, const CoordinationFunction& b) { return a.vehicle() < b.vehicle(); });
  const TotSolution s = solve_team_tot(sorted, o.method, o.nlopt);
  if (!s.report.ok()) throw std::runtime_error("team TOT solve failed: " + s.report.BriefReport());
  return s.theta;
}

std::vector<AgentSetup> agent_setups(const AgreementOptions& options, const std::vector<CoordinationFunction>& functions,
                                     const CommunicationGraph& graph) {
  const int n = graph.size();
  if (static_cast<int>(functions.size()) != n)
    throw std::invalid_argument("agent_setups: one coordination function per vehicle of the graph");
  const int leader = 0;
  const std::vector<int> parent = graph.parents(leader);
  std::vector<int> diameter(static_cast<size_t>(n), 0);
  for (const std::vector<int>& group : graph.components()) {
    int d = 0;
    for (int v : group) d = std::max(d, graph.eccentricity(v));
    for (int v : group) diameter[static_cast<size_t>(v)] = d;
  }
  std::vector<AgentSetup> out(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    AgentSetup& a = out[static_cast<size_t>(i)];
    a.self = i;
    a.team_size = n;
    a.neighbours = graph.neighbours(i);
    if (functions[static_cast<size_t>(i)].vehicle() != i)
      throw std::invalid_argument(fmt::format("agent_setups: function {} is vehicle {}'s", i, functions[static_cast<size_t>(i)].vehicle()));
    a.own_message = encode_coordination_function(functions[static_cast<size_t>(i)]);
    a.own = decode_coordination_function(a.own_message);
    a.leader = leader;
    a.parent = parent[static_cast<size_t>(i)];
    a.diameter = diameter[static_cast<size_t>(i)];
    for (int j : a.neighbours)
      if (parent[static_cast<size_t>(j)] == i) a.children.push_back(j);
    a.options = options;
  }
  return out;
}

AgreementReport run_agreement(AgreementProtocol protocol, const AgreementOptions& options,
                              const std::vector<CoordinationFunction>& functions, const CommunicationGraph& graph,
                              const NetworkOptions& network, std::uint64_t seed, const std::vector<std::string>& names,
                              std::vector<AgentTranscript>* transcripts) {
  if (options.max_rounds < 1) throw std::invalid_argument("run_agreement: max_rounds must be >= 1");
  const int n = graph.size();
  std::vector<std::unique_ptr<AgreementAgent>> agents;
  for (AgentSetup& s : agent_setups(options, functions, graph)) agents.push_back(make_agent(protocol, std::move(s)));
  if (transcripts) transcripts->assign(static_cast<size_t>(n), {});

  AgreementReport rep;
  rep.protocol = protocol;
  rep.theta.assign(static_cast<size_t>(n), NAN);
  rep.agreed.assign(static_cast<size_t>(n), false);
  rep.adopted_s.assign(static_cast<size_t>(n), NAN);
  rep.adopted_round.assign(static_cast<size_t>(n), -1);
  const auto groups = graph.components();
  rep.components = static_cast<int>(groups.size());
  if (groups.size() > 1) rep.groups = describe_components(groups, names);

  LossyChannel channel(graph, network, seed);
  auto note_adoptions = [&](int round) {
    for (int i = 0; i < n; ++i)
      if (agents[static_cast<size_t>(i)]->adopted() && rep.adopted_round[static_cast<size_t>(i)] < 0) {
        rep.adopted_round[static_cast<size_t>(i)] = round;
        rep.adopted_s[static_cast<size_t>(i)] = channel.totals().time_s;
      }
  };
  auto all = [&](auto pred) { return std::all_of(agents.begin(), agents.end(), pred); };
  int round = 0;
  while (round < options.max_rounds && !all([](const auto& a) { return a->adopted(); })) {
    if (all([](const auto& a) { return a->quiet(); })) {
      // Nothing more will be said: the undecided wait out the round limit.
      while (round < options.max_rounds) ++round, channel.idle_round();
      break;
    }
    ++round;
    std::vector<std::vector<Transmission>> outbox(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) outbox[static_cast<size_t>(i)] = agents[static_cast<size_t>(i)]->send(round);
    const std::vector<std::vector<Reception>> inbox = channel.round(outbox);
    for (int i = 0; i < n; ++i) {
      agents[static_cast<size_t>(i)]->receive(round, inbox[static_cast<size_t>(i)]);
      if (transcripts) {
        (*transcripts)[static_cast<size_t>(i)].sent.push_back(outbox[static_cast<size_t>(i)]);
        (*transcripts)[static_cast<size_t>(i)].received.push_back(inbox[static_cast<size_t>(i)]);
      }
    }
    note_adoptions(round);
  }
  for (int i = 0; i < n; ++i)
    if (!agents[static_cast<size_t>(i)]->adopted()) agents[static_cast<size_t>(i)]->give_up();
  note_adoptions(round);

  const ChannelTotals& t = channel.totals();
  rep.messages = t.transmissions;
  rep.receptions = t.receptions;
  rep.losses = t.losses;
  rep.bytes = t.bytes;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const AgreementAgent& a = *agents[static_cast<size_t>(i)];
    rep.theta[static_cast<size_t>(i)] = a.theta();
    rep.agreed[static_cast<size_t>(i)] = a.agreed();
    rep.unagreed += !a.agreed();
    lo = std::min(lo, a.theta());
    hi = std::max(hi, a.theta());
    rep.rounds = std::max(rep.rounds, rep.adopted_round[static_cast<size_t>(i)]);
    rep.agreement_s = std::max(rep.agreement_s, rep.adopted_s[static_cast<size_t>(i)]);
  }
  rep.disagreement_s = n > 0 ? hi - lo : 0.0;
  return rep;
}

}  // namespace cti
