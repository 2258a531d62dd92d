// Agreement on the TOT over an imperfect network (core/network), checked on what the
// protocols output:
//  - with a perfect network every protocol adopts the centralized theta* (leader and flooding
//    bit for bit: they solve the same decoded functions; consensus to 1e-12 relative, the
//    rounding of its averaged sums), on seeded random missions with and without the fuel term;
//  - on connected graphs without loss, leader and flooding still give theta* exactly and
//    consensus comes within its tolerance (team cost within 1e-6 of the optimum, a TOT every
//    vehicle can make);
//  - with loss, every agent's run replays from its transcript alone (same messages sent,
//    same TOT adopted), the same seed gives the same run, and flooding's and leader's TOTs are
//    the centralized solve over exactly the functions each vehicle received;
//  - a disconnected team is reported (groups named), and each group agrees within itself;
//  - the channel: loss frequency, transmission and delay times, codec round trips;
//  - the closed loop: a perfect network flies exactly as the ideal exchange; over a lossy one,
//    vehicles that did not agree keep flying their previous plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <limits>
#include <set>
#include <sstream>

#include "core/coordination/team_tot.hpp"
#include "core/model/scenario_io.hpp"
#include "core/network/agreement.hpp"
#include "core/network/communication_graph.hpp"
#include "core/network/lossy_channel.hpp"
#include "core/network/message_codec.hpp"
#include "core/planning/plan_check.hpp"
#include "core/simulation/simulator.hpp"
#include "formulations/decoupled.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

using testing_support::random_scenario;

const AgreementProtocol kProtocols[] = {AgreementProtocol::Leader, AgreementProtocol::Flooding,
                                        AgreementProtocol::Consensus};

struct Mission {
  Scenario s;
  TeamPlan ideal;  // the ideal exchange: theta* of the decoded functions
  std::string label;
};

Mission mission(unsigned seed, int vehicles, bool fuel) {
  Mission m;
  m.s = random_scenario(seed, 20, vehicles, 4);
  if (fuel) m.s.weights.w_F = 0.01;
  m.ideal = DecoupledFormulation().plan(m.s, PlanningState::initial(m.s));
  m.label = "random_scenario(seed " + std::to_string(seed) + ", 20 threats, " + std::to_string(vehicles) +
            " vehicles, k 4)" + (fuel ? " with w_F = 0.01" : "");
  return m;
}

std::vector<std::string> names(const Scenario& s) {
  std::vector<std::string> n;
  for (const VehicleSpec& v : s.vehicles) n.push_back(v.id);
  return n;
}

CommunicationGraph all_to_all(int n) {
  return communication_graph(NetworkOptions{}, std::vector<VehicleSpec>(static_cast<size_t>(n)), {});
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

TEST(Agreement, PerfectNetworkEveryProtocolAdoptsTheCentralizedTot) {
  int runs = 0;
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (int n : {2, 3, 5, 8, 12})
      for (bool fuel : {false, true}) {
        const Mission m = mission(seed, n, fuel);
        SCOPED_TRACE(m.label);
        const CommunicationGraph g = all_to_all(n);
        for (AgreementProtocol p : kProtocols) {
          SCOPED_TRACE(to_string(p));
          const AgreementReport r = run_agreement(p, {}, m.ideal.coordination, g, m.s.network, 1, names(m.s));
          EXPECT_EQ(r.unagreed, 0);
          EXPECT_EQ(r.losses, 0);
          EXPECT_EQ(r.components, 1);
          EXPECT_EQ(r.agreement_s, 0.0);  // no delay, unlimited bandwidth
          for (int i = 0; i < n; ++i) {
            if (p == AgreementProtocol::Consensus)
              EXPECT_LE(relative(r.theta[i], m.ideal.tot), 1e-12) << "vehicle " << i << ": " << r.theta[i] << " vs " << m.ideal.tot;
            else
              EXPECT_EQ(r.theta[i], m.ideal.tot) << "vehicle " << i;
          }
          ++runs;
        }
      }
  EXPECT_EQ(runs, 8 * 5 * 2 * 3);
}

TEST(Agreement, PerfectNetworkPlansEqualTheIdealExchange) {
  for (unsigned seed : {3u, 11u}) {
    const Mission m = mission(seed, 6, false);
    for (AgreementProtocol e : kProtocols) {
      DecoupledOptions o;
      o.protocol = e;
      const TeamPlan p = DecoupledFormulation(o).plan(m.s, PlanningState::initial(m.s));
      ASSERT_TRUE(p.properties.flag("common_tot"));
      EXPECT_TRUE(*p.properties.flag("common_tot"));
      EXPECT_TRUE(check_plan(m.s, PlanningState::initial(m.s), p).ok());  // simultaneous arrival checked
      EXPECT_NEAR(p.tot, m.ideal.tot, 1e-12 * m.ideal.tot) << m.label;
      EXPECT_NEAR(p.team_cost, m.ideal.team_cost, 1e-9 * std::abs(m.ideal.team_cost)) << m.label;
      ASSERT_EQ(p.vehicles.size(), m.ideal.vehicles.size());
      for (size_t i = 0; i < p.vehicles.size(); ++i) {
        EXPECT_EQ(p.vehicles[i].candidate, m.ideal.vehicles[i].candidate) << m.label;
        EXPECT_NEAR(p.vehicles[i].speed, m.ideal.vehicles[i].speed, 1e-9) << m.label;
      }
      EXPECT_GT(p.communication_bytes, 0u);
    }
  }
}

// Undirected graphs on n vehicles that are connected but not complete.
std::vector<std::pair<std::string, CommunicationGraph>> sparse_graphs(int n, unsigned seed) {
  std::vector<std::pair<std::string, CommunicationGraph>> out;
  CommunicationGraph path(n), ring(n), star(n), random(n);
  for (int i = 0; i + 1 < n; ++i) path.link(i, i + 1), ring.link(i, i + 1);
  if (n > 2) ring.link(n - 1, 0);
  for (int i = 0; i + 1 < n; ++i) star.link(n - 1, i);  // the leader (0) is a leaf
  std::mt19937_64 rng(seed);
  for (int i = 1; i < n; ++i) random.link(i, static_cast<int>(rng() % static_cast<unsigned>(i)));  // a random tree
  for (int e = 0; e < n / 2; ++e) {
    const int a = static_cast<int>(rng() % static_cast<unsigned>(n)), b = static_cast<int>(rng() % static_cast<unsigned>(n));
    if (a != b) random.link(a, b);
  }
  out = {{"path", path}, {"ring", ring}, {"star", star}, {"random tree plus chords", random}};
  return out;
}

TEST(Agreement, ConnectedGraphsWithoutLossReachTheOptimum) {
  for (unsigned seed = 1; seed <= 5; ++seed)
    for (int n : {3, 6, 10})
      for (bool fuel : {false, true}) {
        const Mission m = mission(seed, n, fuel);
        const double best = team_cost(m.ideal.coordination, m.ideal.tot);
        for (const auto& [gname, g] : sparse_graphs(n, seed)) {
          SCOPED_TRACE(m.label + " over a " + gname);
          ASSERT_EQ(g.components().size(), 1u);
          for (AgreementProtocol p : kProtocols) {
            SCOPED_TRACE(to_string(p));
            AgreementOptions o;
            o.max_rounds = 200000;
            const AgreementReport r = run_agreement(p, o, m.ideal.coordination, g, m.s.network, seed);
            ASSERT_EQ(r.unagreed, 0);
            for (int i = 0; i < n; ++i) {
              if (p != AgreementProtocol::Consensus) {
                EXPECT_EQ(r.theta[i], m.ideal.tot) << "vehicle " << i;
                continue;
              }
              // Consensus: a TOT every vehicle can make, within the tolerance of the optimum.
              const double cost = team_cost(m.ideal.coordination, r.theta[i]);
              ASSERT_TRUE(std::isfinite(cost)) << "vehicle " << i << " adopted " << r.theta[i];
              EXPECT_LE((cost - best) / std::abs(best), 1e-6) << "vehicle " << i << " adopted " << r.theta[i]
                                                              << ", theta* " << m.ideal.tot;
            }
          }
        }
      }
}

NetworkOptions lossy(double loss);

// Push-sum over running sums loses no mass to a lost message: given the rounds, consensus
// still reaches the optimum (a plain neighbour average would settle on a biased one).
TEST(Agreement, ConsensusUnderLossStillReachesTheOptimum) {
  int runs = 0;
  for (unsigned seed = 1; seed <= 5; ++seed)
    for (int n : {4, 9})
      for (bool fuel : {false, true}) {
        const Mission m = mission(seed, n, fuel);
        const double best = team_cost(m.ideal.coordination, m.ideal.tot);
        auto graphs = sparse_graphs(n, seed);
        graphs.emplace_back("complete graph", all_to_all(n));
        for (const auto& [gname, g] : graphs)
          for (double loss : {0.3, 0.5}) {
            SCOPED_TRACE(m.label + " over a " + gname + ", loss " + std::to_string(loss));
            AgreementOptions o;
            o.max_rounds = 200000;
            const AgreementReport r = run_agreement(AgreementProtocol::Consensus, o, m.ideal.coordination, g, lossy(loss), seed);
            ASSERT_EQ(r.unagreed, 0);
            EXPECT_GT(r.losses, 0);
            for (int i = 0; i < n; ++i) {
              const double cost = team_cost(m.ideal.coordination, r.theta[i]);
              ASSERT_TRUE(std::isfinite(cost)) << "vehicle " << i << " adopted " << r.theta[i];
              EXPECT_LE((cost - best) / std::abs(best), 1e-6) << "vehicle " << i << " adopted " << r.theta[i]
                                                              << ", theta* " << m.ideal.tot;
            }
            ++runs;
          }
      }
  EXPECT_EQ(runs, 5 * 2 * 2 * 5 * 2);
}

NetworkOptions lossy(double loss) {
  NetworkOptions o;
  o.loss = loss;
  o.delay_s = 0.02;
  o.delay_max_s = 0.2;
  o.bandwidth = 20000.0;
  return o;
}

bool same_bytes(const std::vector<Transmission>& a, const std::vector<Transmission>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k].to != b[k].to || *a[k].bytes != *b[k].bytes) return false;
  return true;
}

// The transcript's rounds fed to a fresh agent built from the setup alone.
void expect_replays(AgreementProtocol p, const AgreementOptions& o, const Mission& m, const CommunicationGraph& g,
                    const AgreementReport& r, const std::vector<AgentTranscript>& transcripts) {
  const std::vector<AgentSetup> setups = agent_setups(o, m.ideal.coordination, g);
  for (size_t i = 0; i < setups.size(); ++i) {
    std::unique_ptr<AgreementAgent> a = make_agent(p, setups[i]);
    const AgentTranscript& t = transcripts[i];
    for (size_t round = 0; round < t.received.size(); ++round) {
      ASSERT_TRUE(same_bytes(a->send(static_cast<int>(round + 1)), t.sent[round]))
          << "vehicle " << i << " sends other bytes in round " << round + 1;
      a->receive(static_cast<int>(round + 1), t.received[round]);
    }
    if (!a->adopted()) a->give_up();
    EXPECT_EQ(a->theta(), r.theta[i]) << "vehicle " << i;
    EXPECT_EQ(a->agreed(), r.agreed[i]) << "vehicle " << i;
  }
}

TEST(Agreement, LossyRunsReplayFromEachVehiclesMessagesAlone) {
  for (unsigned seed = 1; seed <= 4; ++seed)
    for (double loss : {0.1, 0.3, 0.5}) {
      const Mission m = mission(seed, 7, seed % 2 == 0);
      for (const auto& [gname, g] : sparse_graphs(7, seed)) {
        for (AgreementProtocol p : kProtocols) {
          SCOPED_TRACE(m.label + " over a " + gname + ", loss " + std::to_string(loss) + ", " + to_string(p));
          AgreementOptions o;
          o.max_rounds = 40;  // some vehicles run out of rounds
          std::vector<AgentTranscript> t;
          const AgreementReport r = run_agreement(p, o, m.ideal.coordination, g, lossy(loss), seed, {}, &t);
          expect_replays(p, o, m, g, r, t);
          const AgreementReport again = run_agreement(p, o, m.ideal.coordination, g, lossy(loss), seed);
          EXPECT_EQ(again.theta, r.theta);
          EXPECT_EQ(again.losses, r.losses);
          EXPECT_EQ(again.agreement_s, r.agreement_s);
          EXPECT_GT(r.losses, 0);
        }
      }
    }
}

TEST(Agreement, ASeedGivesItsOwnLosses) {
  const Mission m = mission(2, 8, false);
  const CommunicationGraph g = all_to_all(8);
  std::set<long long> losses;
  for (unsigned seed = 1; seed <= 6; ++seed)
    losses.insert(run_agreement(AgreementProtocol::Flooding, {}, m.ideal.coordination, g, lossy(0.3), seed).losses);
  EXPECT_GT(losses.size(), 2u);
}

// What a vehicle received, decoded: the functions (own included) and, from its parent, theta.
struct Heard {
  std::map<int, CoordinationFunction> functions;
  std::optional<double> theta_from_parent;
};

Heard heard(const AgentSetup& a, const AgentTranscript& t) {
  Heard h;
  h.functions[a.self] = a.own;
  for (const auto& round : t.received)
    for (const Reception& r : round) {
      const GossipMessage g = decode_gossip(*r.bytes);
      for (const auto& bytes : g.functions) {
        CoordinationFunction f = decode_coordination_function(bytes);
        h.functions.emplace(f.vehicle(), f);
      }
      if (r.from == a.parent && g.has_theta && !h.theta_from_parent) h.theta_from_parent = g.theta;
    }
  return h;
}

double oracle(const std::map<int, CoordinationFunction>& functions) {
  std::vector<CoordinationFunction> v;
  for (const auto& [i, f] : functions) v.push_back(f);
  return solve_team_tot(v, TotMethod::Exact).theta;
}

TEST(Agreement, FloodingAndLeaderAdoptTheOptimumOfWhatTheyReceived) {
  int partial = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Mission m = mission(seed, 9, false);
    for (const auto& [gname, g] : sparse_graphs(9, seed))
      for (AgreementProtocol p : {AgreementProtocol::Leader, AgreementProtocol::Flooding}) {
        SCOPED_TRACE(m.label + " over a " + gname + ", " + to_string(p));
        AgreementOptions o;
        o.max_rounds = 6;
        std::vector<AgentTranscript> t;
        const AgreementReport r = run_agreement(p, o, m.ideal.coordination, g, lossy(0.4), seed, {}, &t);
        const std::vector<AgentSetup> setups = agent_setups(o, m.ideal.coordination, g);
        for (size_t i = 0; i < setups.size(); ++i) {
          const Heard h = heard(setups[i], t[i]);
          const bool all = h.functions.size() == setups.size();
          if (p == AgreementProtocol::Flooding) {
            EXPECT_EQ(r.agreed[i], all) << "vehicle " << i;
            EXPECT_EQ(r.theta[i], oracle(h.functions)) << "vehicle " << i;
          } else if (i == 0) {  // the leader: agreed once it held every function
            EXPECT_EQ(r.agreed[i], all) << "the leader";
            EXPECT_EQ(r.theta[i], oracle(h.functions)) << "the leader";
          } else if (h.theta_from_parent) {
            EXPECT_TRUE(r.agreed[i]) << "vehicle " << i;
            EXPECT_EQ(r.theta[i], *h.theta_from_parent) << "vehicle " << i;
          } else {
            EXPECT_FALSE(r.agreed[i]) << "vehicle " << i;
            EXPECT_EQ(r.theta[i], oracle(h.functions)) << "vehicle " << i;
          }
          if (all && r.agreed[i]) EXPECT_EQ(r.theta[i], m.ideal.tot) << "vehicle " << i;
          partial += !r.agreed[i];
        }
      }
  }
  EXPECT_GT(partial, 0) << "no vehicle ran out of rounds: the fallback went untested";
}

TEST(Agreement, ADisconnectedTeamIsReportedAndEachGroupAgreesWithinItself) {
  Mission m = mission(4, 6, false);
  m.s.network.topology = NetworkTopology::Edges;
  m.s.network.edges = {{"V0", "V1"}, {"V1", "V2"}, {"V3", "V4"}, {"V4", "V5"}};
  std::vector<Vec2> at;
  for (const VehicleSpec& v : m.s.vehicles) at.push_back(v.start);
  const CommunicationGraph g = communication_graph(m.s.network, m.s.vehicles, at);
  const std::vector<CoordinationFunction>& f = m.ideal.coordination;
  const AgreementReport r = run_agreement(AgreementProtocol::Flooding, {}, f, g, m.s.network, 1, names(m.s));
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.groups, "{V0, V1, V2} | {V3, V4, V5}");
  EXPECT_EQ(r.unagreed, 6);
  EXPECT_EQ(r.rounds, AgreementOptions{}.max_rounds);
  EXPECT_EQ(r.theta[0], oracle({{0, f[0]}, {1, f[1]}, {2, f[2]}}));
  EXPECT_EQ(r.theta[2], r.theta[0]);
  EXPECT_EQ(r.theta[3], oracle({{3, f[3]}, {4, f[4]}, {5, f[5]}}));
  EXPECT_EQ(r.theta[5], r.theta[3]);
  for (AgreementProtocol p : {AgreementProtocol::Leader, AgreementProtocol::Consensus}) {
    const AgreementReport q = run_agreement(p, {}, f, g, m.s.network, 1, names(m.s));
    EXPECT_EQ(q.components, 2) << to_string(p);
    EXPECT_EQ(q.unagreed, 6) << to_string(p);  // the leader never holds every function; no one hears the whole team
    if (p == AgreementProtocol::Consensus) {  // each group settles on its own optimum
      EXPECT_LE(relative(q.theta[0], r.theta[0]), 1e-9);
      EXPECT_LE(relative(q.theta[4], r.theta[4]), 1e-9);
    }
  }
  // Through the formulation: the plan says so.
  DecoupledOptions o;
  o.protocol = AgreementProtocol::Flooding;
  const TeamPlan p = DecoupledFormulation(o).plan(m.s, PlanningState::initial(m.s));
  EXPECT_NE(p.notes.find("split into 2 groups out of each other's reach: {V0, V1, V2} | {V3, V4, V5}"), std::string::npos)
      << p.notes;
  EXPECT_EQ(p.properties.count("unagreed_vehicles"), 6);
  EXPECT_EQ(p.properties.text("network_groups"), "{V0, V1, V2} | {V3, V4, V5}");
  // The groups fly to their own TOTs: each vehicle's trajectory, walked, arrives at the one
  // it adopted, and the plan says the team does not share one.
  EXPECT_EQ(p.properties.flag("common_tot"), false);
  const PlanningState st = PlanningState::initial(m.s);
  PlanCheckOptions own;
  own.simultaneous = false;
  const PlanCheck c = check_plan(m.s, st, p, own);
  EXPECT_TRUE(c.ok()) << c.summary(m.s);
  EXPECT_FALSE(check_plan(m.s, st, p).ok());  // and they do not arrive together
  double latest = -std::numeric_limits<double>::infinity();
  for (const VehiclePlan& v : p.vehicles) {
    const double arrival = v.trajectory.start_time() + v.trajectory.duration();
    ASSERT_TRUE(v.properties.real("adopted_tot_s")) << v.id;
    const double adopted = *v.properties.real("adopted_tot_s");
    EXPECT_NEAR(arrival, adopted, 1e-9 * arrival) << v.id;
    latest = std::max(latest, adopted);
  }
  EXPECT_EQ(p.tot, latest);
}

TEST(LossyChannel, LosesTheStatedShareAndTimesTransmissions) {
  CommunicationGraph g(2);
  g.link(0, 1);
  NetworkOptions o;
  o.loss = 0.3;
  LossyChannel c(g, o, 7);
  const auto bytes = std::make_shared<const std::vector<std::uint8_t>>(10, 0);
  const int n = 20000;
  for (int k = 0; k < n; ++k) c.round({{Transmission{{1}, bytes}}, {}});
  const double share = static_cast<double>(c.totals().losses) / n;
  EXPECT_NEAR(share, 0.3, 4.0 * std::sqrt(0.3 * 0.7 / n));  // 4 sigma
  EXPECT_EQ(c.totals().losses + c.totals().receptions, n);
  EXPECT_EQ(c.totals().bytes, 10u * n);

  // Two messages from one sender go out one after the other: 100 + 300 bytes at 1000 B/s,
  // then 0.5 s of delay.
  NetworkOptions t;
  t.bandwidth = 1000.0;
  t.delay_s = 0.5;
  LossyChannel d(g, t, 1);
  const auto a = std::make_shared<const std::vector<std::uint8_t>>(100, 0);
  const auto b = std::make_shared<const std::vector<std::uint8_t>>(300, 0);
  const auto in = d.round({{Transmission{{1}, a}, Transmission{{1}, b}}, {}});
  EXPECT_DOUBLE_EQ(d.totals().time_s, 0.9);
  ASSERT_EQ(in[1].size(), 2u);
  EXPECT_EQ(in[1][0].bytes->size(), 100u);

  // Random delays: inside [lo, hi]; with one message per round the round lasts its delay.
  NetworkOptions r;
  r.delay_s = 0.1;
  r.delay_max_s = 0.3;
  LossyChannel e(g, r, 3);
  double last = 0.0, lo = 1.0, hi = 0.0;
  for (int k = 0; k < 2000; ++k) {
    e.round({{Transmission{{1}, a}}, {}});
    const double dt = e.totals().time_s - last;
    last = e.totals().time_s;
    lo = std::min(lo, dt), hi = std::max(hi, dt);
  }
  EXPECT_GE(lo, 0.1);
  EXPECT_LE(hi, 0.3);
  EXPECT_NEAR(e.totals().time_s / 2000, 0.2, 0.01);  // the uniform's mean, 4.5 sigma
  EXPECT_THROW(e.round({{}, {Transmission{{1}, a}}}), std::invalid_argument);  // 1 cannot address itself
}

TEST(MessageCodec, RoundTripsAndRejectsTruncatedBytes) {
  GossipMessage g;
  g.sender = 3;
  g.holds = {true, false, true, true, false, false, false, false, true, true};
  g.has_theta = true;
  g.theta = 123.456;
  g.functions = {{1, 2, 3}, {}};
  const std::vector<std::uint8_t> gb = encode(g);
  const GossipMessage g2 = decode_gossip(gb);
  EXPECT_EQ(g2.sender, 3);
  EXPECT_EQ(g2.holds, g.holds);
  EXPECT_EQ(g2.theta, g.theta);
  EXPECT_EQ(g2.functions, g.functions);
  ConsensusMessage c;
  c.sender = 1;
  c.heard = {true, false, true};
  c.feasible = {{1.0, 2.0}, {3.0, 4.5}};
  c.entries = {{1.5, 1.0, 10.0, 1.0, 2.0, 3.0, 4.0, 5.0}};
  const std::vector<std::uint8_t> cb = encode(c);
  const ConsensusMessage c2 = decode_consensus(cb);
  EXPECT_EQ(c2.heard, c.heard);
  EXPECT_EQ(c2.feasible, c.feasible);
  ASSERT_EQ(c2.entries.size(), 1u);
  EXPECT_EQ(c2.entries[0].c, 4.0);
  EXPECT_EQ(c2.entries[0].weight, 5.0);
  for (const auto* bytes : {&gb, &cb})
    for (size_t cut = 0; cut < bytes->size(); ++cut) {
      const std::vector<std::uint8_t> part(bytes->begin(), bytes->begin() + static_cast<long>(cut));
      EXPECT_THROW(bytes == &gb ? (void)decode_gossip(part) : (void)decode_consensus(part), std::invalid_argument)
          << "cut at " << cut;
    }
}

// ---------------------------------------------------------------------------------------
// The closed loop.

Scenario popup_mission() {
  Scenario s = load_scenario(testing_support::source_path("experiments/scenarios/magicc_lab.yaml"));
  return s;
}

TEST(AgreementInClosedLoop, APerfectNetworkFliesAsTheIdealExchange) {
  const Scenario s = popup_mission();
  const SimulationResult ideal = simulate(s, DecoupledFormulation());
  ASSERT_FALSE(ideal.replans.empty()) << "the mission should replan";
  for (AgreementProtocol e : {AgreementProtocol::Leader, AgreementProtocol::Flooding}) {
    DecoupledOptions o;
    o.protocol = e;
    const SimulationResult r = simulate(s, DecoupledFormulation(o));
    ASSERT_EQ(r.vehicles.size(), ideal.vehicles.size());
    for (size_t i = 0; i < r.vehicles.size(); ++i) {
      EXPECT_EQ(r.vehicles[i].arrival_time, ideal.vehicles[i].arrival_time);
      EXPECT_EQ(r.vehicles[i].hits, ideal.vehicles[i].hits);
    }
    EXPECT_EQ(r.tot_spread, ideal.tot_spread);
    EXPECT_EQ(r.kept_previous_plans, 0);
    for (const ReplanEvent& ev : r.replans) EXPECT_EQ(ev.agreement_s, 0.0);
  }
}

TEST(AgreementInClosedLoop, VehiclesThatDidNotAgreeKeepTheirPreviousPlan) {
  Scenario s = popup_mission();
  s.network.loss = 0.6;
  s.network.delay_s = 0.05;
  DecoupledOptions o;
  o.protocol = AgreementProtocol::Leader;
  o.max_rounds = 2;  // too few for some vehicles at this loss
  int kept = 0, agreed = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    s.network.seed = seed;
    const SimulationResult r = simulate(s, DecoupledFormulation(o));
    for (const ReplanEvent& ev : r.replans) {
      if (ev.plan < 0) continue;
      const TeamPlan& p = r.plans[static_cast<size_t>(ev.plan)].plan;
      ASSERT_TRUE(p.properties.text("protocol"));
      std::set<std::string> kept_ids(ev.kept_previous.begin(), ev.kept_previous.end());
      for (size_t e = 0; e < p.vehicles.size(); ++e) {
        EXPECT_EQ(kept_ids.count(p.vehicles[e].id) == 1, !p.vehicles[e].adopted) << p.vehicles[e].id;
        (p.vehicles[e].adopted ? agreed : kept) += 1;
      }
      EXPECT_EQ(ev.agreement_s, p.agreement_s);
      EXPECT_GE(ev.applied_time, ev.requested_time + ev.agreement_s - 1e-9);
      EXPECT_GT(ev.agreement_s, 0.0);
    }
    int sum = 0;
    for (const ReplanEvent& ev : r.replans) sum += static_cast<int>(ev.kept_previous.size());
    EXPECT_EQ(r.kept_previous_plans, sum);
    // A vehicle that kept its previous plan still aims at that plan's TOT.
    for (size_t i = 0; i < r.vehicles.size(); ++i) {
      double planned = r.plans.front().plan.vehicles[i].tot;
      for (const ReplanEvent& ev : r.replans) {
        if (ev.plan < 0 || std::isnan(ev.applied_time)) continue;
        const TeamPlan& p = r.plans[static_cast<size_t>(ev.plan)].plan;
        for (size_t e = 0; e < p.vehicles.size(); ++e)
          if (p.vehicles[e].vehicle == static_cast<int>(i) && p.vehicles[e].adopted) planned = p.vehicles[e].tot;
      }
      EXPECT_EQ(r.vehicles[i].planned_tot, planned) << r.vehicles[i].id << ", seed " << seed;
    }
  }
  EXPECT_GT(kept, 0) << "no vehicle missed a replan: the test checks nothing";
  EXPECT_GT(agreed, 0);
}

}  // namespace
}  // namespace cti
