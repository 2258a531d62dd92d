// Mission replays (experiments/replay): the track codec, the data a replay carries, and the
// page it is embedded in. What the page draws is checked in a browser by tests/browser.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "core/model/geometry.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/records/simulation_events.hpp"
#include "experiments/replay/replay_data.hpp"
#include "experiments/replay/replay_html.hpp"
#include "experiments/replay/track_codec.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(TrackCodec, RandomRunsRoundTripExactly) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> jump(-(int64_t{1} << 40), int64_t{1} << 40);
  std::uniform_int_distribution<int> small(-3, 3);
  for (size_t n : {0, 1, 2, 3, 17, 1000}) {
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<int64_t> xy(2 * n);
      for (size_t k = 0; k < 2 * n; ++k)
        xy[k] = trial % 2 ? jump(rng) : (k >= 2 ? xy[k - 2] + 1000 + small(rng) : jump(rng));
      std::string bytes = "prefix";
      append_track_run(xy, bytes);
      size_t pos = 6;
      EXPECT_EQ(decode_track_run(bytes, pos, n), xy) << "n = " << n << ", trial " << trial;
      EXPECT_EQ(pos, bytes.size());
    }
  }
}

TEST(TrackCodec, SmoothFlightCostsAboutOneBytePerCoordinate) {
  // A 60 m turn radius at 12 m/s sampled at 10 Hz, in millimetre quanta.
  std::vector<int64_t> xy;
  const double r = 60.0, step = 1.2 / r;
  for (int k = 0; k < 10000; ++k) {
    const double a = k * step;
    xy.push_back(std::llround(1000 * (5000 + r * std::cos(a))));
    xy.push_back(std::llround(1000 * (7000 + r * std::sin(a))));
  }
  std::string bytes;
  append_track_run(xy, bytes);
  EXPECT_LT(bytes.size(), 2.1 * 10000) << "second differences of a smooth turn are a few quanta";
  std::vector<int64_t> straight;
  for (int k = 0; k < 1000; ++k) straight.insert(straight.end(), {1234 + 1200 * k, -99 + 700 * k});
  bytes.clear();
  append_track_run(straight, bytes);
  EXPECT_LE(bytes.size(), 2000u + 10u);
}

TEST(TrackCodec, TruncatedStreamIsAnError) {
  std::string bytes;
  append_track_run({1, 2, 300000, 4, 5, 6}, bytes);
  size_t pos = 0;
  EXPECT_THROW(decode_track_run(bytes.substr(0, bytes.size() - 1), pos, 3), std::invalid_argument);
  bytes.back() = static_cast<char>(0x80);
  pos = 0;
  EXPECT_THROW(decode_track_run(bytes, pos, 3), std::invalid_argument);
}

TEST(Base64, Rfc4648VectorsAndRandomRoundTrips) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    EXPECT_EQ(base64_encode(plain), coded);
    EXPECT_EQ(base64_decode(coded), plain);
  }
  std::mt19937 rng(3);
  for (int n = 0; n < 64; ++n) {
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(rng());
    EXPECT_EQ(base64_decode(base64_encode(s)), s);
  }
  EXPECT_THROW(base64_decode("Zm9"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Zm!v"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Z=9v"), std::invalid_argument);
}

// The paper's lab mission flown closed loop with a planning latency, so that it has pop-ups,
// replans, stretches flown blind and arrivals between ticks.
const SimulationResult& lab_flight() {
  static const SimulationResult r = [] {
    const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
    SimulationOptions o = s.simulation;
    o.latency = LatencyModel::Fixed;
    o.latency_s = 7.5;
    return simulate(s, *builtin_formulations().create("decoupled"), o);
  }();
  return r;
}

TEST(ReplayData, TracksDecodeToEverySimulatedSample) {
  const SimulationResult& r = lab_flight();
  const nlohmann::json d = replay_data(r);
  EXPECT_EQ(d["format"], kReplayFormat);
  const double q = d["quantum"].get<double>();
  EXPECT_LE(q, 1e-6 * r.scenario.field.diagonal());
  EXPECT_GT(q, 0.4e-6 * r.scenario.field.diagonal());
  const double ox = d["origin"][0].get<double>(), oy = d["origin"][1].get<double>();
  const double dt = r.control_period;

  // Every sample, once, at its time, rounded to the quantum and no further.
  std::map<std::pair<int, long long>, Vec2> decoded;  // time in nanoseconds
  auto key = [](int v, double t) { return std::make_pair(v, std::llround(t * 1e9)); };
  for (const ReplayTrackPoint& p : replay_track_points(d)) decoded[key(p.vehicle, p.time)] = p.position;
  ASSERT_EQ(decoded.size(), r.samples.size());
  double worst = 0.0;
  for (const SimulationSample& s : r.samples) {
    const auto it = decoded.find(key(s.vehicle, s.time));
    ASSERT_NE(it, decoded.end()) << "vehicle " << s.vehicle << " t = " << s.time;
    worst = std::max(worst, (it->second - s.position).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(worst, 0.5 * q * (1 + 1e-9)) << "positions are rounded to the quantum, no further";
  EXPECT_EQ(d["tracks"]["off_tick"].size(), r.arrivals.size()) << "only the arrivals fall between ticks";

  // The ticks flown blind are exactly those with in_latency samples.
  std::set<long long> blind, listed;
  for (const SimulationSample& s : r.samples)
    if (s.in_latency && std::abs(s.time / dt - std::round(s.time / dt)) < 1e-6) blind.insert(std::llround(s.time / dt));
  for (const nlohmann::json& iv : d["latency_ticks"])
    for (long long k = iv[0].get<long long>(); k <= iv[1].get<long long>(); ++k) listed.insert(k);
  EXPECT_FALSE(blind.empty()) << "the fixed latency holds the team";
  EXPECT_EQ(listed, blind);

  // Pop-ups with who detected them and when; every plan in force; the event table.
  size_t detected = 0;
  for (const DetectionEvent& e : r.detections) {
    EXPECT_DOUBLE_EQ(d["threats"]["detected"][e.threat].get<double>(), e.time);
    EXPECT_EQ(d["threats"]["detected_by"][e.threat].get<int>(), e.vehicle);
    ++detected;
  }
  EXPECT_GT(detected, 0u);
  for (size_t j = 0; j < r.scenario.threats.size(); ++j)
    EXPECT_EQ(d["threats"]["popup"][j].get<bool>(), r.scenario.threats[j].detection != Detection::Known);
  ASSERT_EQ(d["plans"].size(), r.plans.size());
  for (size_t p = 0; p < r.plans.size(); ++p) {
    EXPECT_DOUBLE_EQ(d["plans"][p]["applied_time"].get<double>(), r.plans[p].applied_time);
    const nlohmann::json& vs = d["plans"][p]["vehicles"];
    ASSERT_EQ(vs.size(), r.plans[p].plan.vehicles.size());
    for (size_t i = 0; i < vs.size(); ++i) {
      const nlohmann::json& v = vs[i];
      const VehiclePlan& vp = r.plans[p].plan.vehicles[i];
      EXPECT_EQ(v["vehicle"].get<int>(), vp.vehicle);
      // The polyline starts where the trajectory does, and its length is the arc's to within
      // its chords (at most 10 degrees each: a relative 1.3e-3) and the rounding.
      const size_t n = v["points"][0].get<size_t>();
      const std::string coded = base64_decode(v["points"][1].get<std::string>());
      size_t at = 0;
      const std::vector<int64_t> pts = decode_track_run(coded, at, n);
      EXPECT_EQ(at, coded.size());
      double len = 0.0;
      for (size_t k = 2; k + 1 < pts.size(); k += 2)
        len += std::hypot(static_cast<double>(pts[k] - pts[k - 2]), static_cast<double>(pts[k + 1] - pts[k - 1])) * q;
      EXPECT_NEAR(len, vp.trajectory.length(), 1.3e-3 * vp.trajectory.length() + 2.0 * static_cast<double>(n) * q);
      EXPECT_LE(len, vp.trajectory.length() + 2.0 * static_cast<double>(n) * q) << "chords are never longer than arcs";
      const Vec2 a = vp.trajectory.at(vp.trajectory.start_time()).position;
      const Vec2 b = vp.trajectory.at(vp.trajectory.end_time()).position;
      EXPECT_NEAR(ox + static_cast<double>(pts[0]) * q, a.x(), q);
      EXPECT_NEAR(ox + static_cast<double>(pts[2 * n - 2]) * q, b.x(), q);
      EXPECT_NEAR(oy + static_cast<double>(pts[2 * n - 1]) * q, b.y(), q);
      EXPECT_NEAR(oy + static_cast<double>(pts[1]) * q, a.y(), q);
    }
  }
  EXPECT_EQ(d["events"].size(), simulation_events(r).size());
}

// At ten times the lab robots' speed with 5 s of latency two robots enter lethal radii: the
// replay marks each entry where and when the simulator scored it.
TEST(ReplayData, MarksEveryHitTheSimulatorCounted) {
  const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  SimulationOptions o = s.simulation;
  o.speed_scale = 10.0;
  o.latency = LatencyModel::Fixed;
  o.latency_s = 5.0;
  const SimulationResult r = simulate(s, *builtin_formulations().create("decoupled"), o);
  ASSERT_GT(r.total_hits, 0) << "the mission this test needs";
  const nlohmann::json hits = replay_data(r)["hits_at"];
  ASSERT_EQ(hits.size(), static_cast<size_t>(r.total_hits));
  std::map<int, std::multiset<std::string>> expected, marked;
  for (size_t i = 0; i < r.vehicles.size(); ++i)
    for (const std::string& id : r.vehicles[i].hit_threats) expected[static_cast<int>(i)].insert(id);
  double last = -1.0;
  for (const nlohmann::json& h : hits) {
    const int v = h[0].get<int>();
    const double t = h[1].get<double>();
    const Vec2 p(h[2].get<double>(), h[3].get<double>());
    const Threat& th = r.scenario.threats.at(h[4].get<size_t>());
    marked[v].insert(th.id);
    EXPECT_GE(t, last) << "in time order";
    last = t;
    EXPECT_NEAR((p - th.position).norm(), th.lethal_radius, 1e-9 * th.lethal_radius)
        << "the entry point is on the lethal circle (the vehicle came from outside)";
    // Between the two samples of its chord, and on it.
    const SimulationSample* before = nullptr;
    const SimulationSample* after = nullptr;
    for (const SimulationSample& smp : r.samples) {
      if (smp.vehicle != v) continue;
      if (smp.time <= t) before = &smp;
      if (smp.time >= t && !after) after = &smp;
    }
    ASSERT_TRUE(before && after);
    EXPECT_LE(after->time - before->time, r.control_period * (1 + 1e-9));
    EXPECT_LT(point_segment_distance(p, before->position, after->position), 1e-9 * r.scenario.field.diagonal());
  }
  EXPECT_EQ(marked, expected);
}

// An arrival a hair before a tick (seen in the fuzz at 200 Hz) keeps its own time: only a time
// that is the tick's to the bit goes into the tick runs.
TEST(ReplayData, ASampleNearlyOnATickKeepsItsTime) {
  SimulationResult r;
  r.scenario.field = {0.0, 0.0, 100.0, 100.0};
  r.control_period = 1.0 / 200.822;
  VehicleSpec v;
  v.id = "A";
  r.scenario.vehicles.push_back(v);
  r.vehicles.push_back(VehicleMetrics{});
  for (int k = 0; k < 5; ++k) {
    SimulationSample smp;
    smp.vehicle = 0;
    smp.time = static_cast<double>(k) * r.control_period;
    smp.position = Vec2(1.0 + k, 2.0);
    r.samples.push_back(smp);
  }
  SimulationSample arrival = r.samples.back();
  arrival.time = 5.0 * r.control_period * (1.0 - 1e-12);
  arrival.position = Vec2(6.0, 2.0);
  r.samples.push_back(arrival);
  const std::vector<ReplayTrackPoint> held = replay_track_points(replay_data(r));
  ASSERT_EQ(held.size(), r.samples.size());
  for (size_t i = 0; i < held.size(); ++i) EXPECT_EQ(held[i].time, r.samples[i].time) << i;
  EXPECT_EQ(held.back().time, arrival.time);
}

// The JSON between the data element's tags.
std::string embedded_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"cti-replay-data\">";
  const size_t a = page.find(open);
  const size_t b = page.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) return "";
  return page.substr(a + open.size(), b - a - open.size());
}

TEST(ReplayHtml, IsOnePageWithItsDataAndNoOutsideResource) {
  SimulationResult r = lab_flight();
  r.scenario.name = "lab </script><script>alert(1)</script> & <b>";
  const nlohmann::json extra = {{"scenario_file", "a/b.yaml"}};
  const std::string page = replay_html(r, extra);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find('@' + std::string("DATA@")), std::string::npos) << "every placeholder is filled";
  size_t scripts = 0;
  for (size_t at = 0; (at = page.find("</script>", at)) != std::string::npos; ++at) ++scripts;
  EXPECT_EQ(scripts, 2u) << "a name with </script> in it cannot end the data element";
  EXPECT_NE(page.find("<title>cti replay: lab &lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;b&gt; (decoupled)</title>"),
            std::string::npos);
  const nlohmann::json data = nlohmann::json::parse(embedded_data(page));
  EXPECT_EQ(data, replay_data(r, extra));
  EXPECT_EQ(data["scenario"], r.scenario.name);
}

// An hour of 100 vehicles at 10 Hz: 3.6 million samples of constant-speed flight through turns
// of the radii cti plans with. The page must stay under 20 MB.
TEST(ReplayHtml, AnHourOfAHundredVehiclesAtTenHertzIsUnderTwentyMegabytes) {
  SimulationResult r;
  r.scenario.name = "hour";
  r.scenario.field = {0.0, 0.0, 40000.0, 40000.0};
  r.control_period = 0.1;
  r.formulation = "decoupled";
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nv = 100, ticks = 36000;
  for (int v = 0; v < nv; ++v) {
    VehicleSpec spec;
    spec.id = "V" + std::to_string(v);
    spec.start = Vec2(400.0, 400.0 * v);
    spec.target = Vec2(39000.0, 400.0 * v);
    r.scenario.vehicles.push_back(spec);
    VehicleMetrics m;
    m.id = spec.id;
    r.vehicles.push_back(m);
  }
  r.samples.reserve(static_cast<size_t>(nv) * ticks);
  std::vector<Vec2> p(nv);
  std::vector<double> h(nv, 0.0), turn(nv, 0.0);
  for (int v = 0; v < nv; ++v) p[v] = r.scenario.vehicles[v].start;
  for (int k = 0; k < ticks; ++k)
    for (int v = 0; v < nv; ++v) {
      if (k % 300 == 0) turn[v] = u(rng) < 0.5 ? 0.0 : (u(rng) - 0.5) * 0.4;  // rad/s, 60 m radius at most
      h[v] += turn[v] * r.control_period;
      p[v] += 12.0 * r.control_period * Vec2(std::cos(h[v]), std::sin(h[v]));
      SimulationSample s;
      s.time = k * r.control_period;
      s.vehicle = v;
      s.position = p[v];
      s.in_latency = (k / 600) % 10 == 3;
      r.samples.push_back(s);
    }
  r.end_time = (ticks - 1) * r.control_period;
  const std::string page = replay_html(r);
  RecordProperty("bytes", std::to_string(page.size()));
  EXPECT_LT(page.size(), 20u * 1000 * 1000) << page.size() << " bytes";
}

}  // namespace
}  // namespace cti
