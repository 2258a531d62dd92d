// The result records: the one JSON encoding (schema version, cti version, infinite and
// missing numbers), round trips of plans and case records, CSV quoting, the strict number
// reading, name suggestions and writing to the standard output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "core/model/nearest_name.hpp"
#include "core/model/number_text.hpp"
#include "core/model/scenario_io.hpp"
#include "core/model/version.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/records/csv.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/plan_json.hpp"
#include "experiments/records/run_record_json.hpp"
#include "experiments/records/simulation_csv.hpp"
#include "experiments/records/simulation_json.hpp"
#include "experiments/records/timestamp.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- Numbers in JSON ----------------------------------------------------------------------

TEST(JsonNumbers, InfinitiesAreStringsAndNaNIsNull) {
  EXPECT_EQ(number_to_json(kInf), nlohmann::json("inf"));
  EXPECT_EQ(number_to_json(-kInf), nlohmann::json("-inf"));
  EXPECT_TRUE(number_to_json(kNaN).is_null());
  EXPECT_EQ(number_to_json(1.25), nlohmann::json(1.25));
  EXPECT_EQ(number_from_json("inf"), kInf);
  EXPECT_EQ(number_from_json("-inf"), -kInf);
  EXPECT_TRUE(std::isnan(number_from_json(nullptr)));
  EXPECT_EQ(number_from_json(3), 3.0);
  EXPECT_THROW(number_from_json("infinity"), std::invalid_argument);
  EXPECT_THROW(number_from_json(nlohmann::json::array()), std::invalid_argument);
}

TEST(JsonDocument, CarriesTheSchemaAndCtiVersionAndEncodesInfinitiesAnywhere) {
  const nlohmann::json doc = {{"a", {{"b", nlohmann::json::array({1.0, kInf, -kInf, kNaN})}}}};
  const std::string text = json_document_text(doc);
  ASSERT_EQ(text.back(), '\n');
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("schema_version"), kSchemaVersion);
  EXPECT_EQ(j.at("cti_version"), cti_version());
  EXPECT_EQ(j.at("cti_commit"), cti_git_commit());
  const nlohmann::json& b = j["a"]["b"];
  EXPECT_EQ(b[0], 1.0);
  EXPECT_EQ(b[1], "inf");
  EXPECT_EQ(b[2], "-inf");
  EXPECT_TRUE(b[3].is_null());
  // One line for runs.jsonl.
  const std::string line = json_document_text(doc, -1);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
  EXPECT_THROW(json_document_text(nlohmann::json::array()), std::invalid_argument);
}

// --- Plans --------------------------------------------------------------------------------

TeamPlan magicc_plan() {
  const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  return builtin_formulations().create("decoupled")->plan(s, PlanningState::initial(s));
}

TEST(PlanJson, RoundTripGivesBackThePlanIncludingAnUnboundedInterval) {
  TeamPlan plan = magicc_plan();
  ASSERT_FALSE(plan.vehicles.empty());
  ASSERT_FALSE(plan.vehicles[0].trajectory.empty());
  plan.feasible_tot.push_back({plan.tot + 100.0, kInf});  // an unbounded last interval
  const std::string text = json_document_text(nlohmann::json(plan));
  EXPECT_EQ(text.find("null"), std::string::npos) << "no number of a plan is missing";
  const TeamPlan back = nlohmann::json::parse(text).get<TeamPlan>();

  EXPECT_EQ(back.formulation, plan.formulation);
  EXPECT_EQ(back.tot, plan.tot);
  EXPECT_EQ(back.team_cost, plan.team_cost);
  ASSERT_EQ(back.feasible_tot.size(), plan.feasible_tot.size());
  for (size_t i = 0; i < plan.feasible_tot.size(); ++i) EXPECT_EQ(back.feasible_tot[i], plan.feasible_tot[i]);
  EXPECT_EQ(back.feasible_tot.back().hi, kInf);
  EXPECT_EQ(back.communication_bytes, plan.communication_bytes);
  EXPECT_EQ(back.solver_calls, plan.solver_calls);
  EXPECT_EQ(back.solver_reports.size(), plan.solver_reports.size());
  EXPECT_EQ(back.notes, plan.notes);
  EXPECT_EQ(back.timing.total_ms, plan.timing.total_ms);
  EXPECT_EQ(back.timing.search_ms, plan.timing.search_ms);
  EXPECT_TRUE(back.properties.empty());
  ASSERT_EQ(back.vehicles.size(), plan.vehicles.size());
  for (size_t i = 0; i < plan.vehicles.size(); ++i) {
    const VehiclePlan &a = plan.vehicles[i], &b = back.vehicles[i];
    EXPECT_EQ(b.vehicle, a.vehicle);
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.candidate, a.candidate);
    EXPECT_EQ(b.extended, a.extended);
    EXPECT_EQ(b.speed, a.speed);
    EXPECT_EQ(b.tot, a.tot);
    EXPECT_EQ(b.cost, a.cost);
    EXPECT_EQ(b.waypoints, a.waypoints);
    EXPECT_EQ(b.trajectory.segments().size(), a.trajectory.segments().size());
    EXPECT_EQ(b.trajectory.speed(), a.trajectory.speed());
    EXPECT_EQ(b.trajectory.start_time(), a.trajectory.start_time());
    // The length is recomputed from the segments read back.
    EXPECT_NEAR(b.trajectory.length(), a.trajectory.length(), 1e-9 * a.trajectory.length());
    EXPECT_EQ(b.trajectory_report.message, a.trajectory_report.message);
    EXPECT_EQ(b.trajectory_report.length_matched, a.trajectory_report.length_matched);
  }
  // And the document of what was read back is the document written.
  EXPECT_EQ(nlohmann::json(back), nlohmann::json::parse(nlohmann::json(plan).dump()));
}

// --- Simulation summaries -------------------------------------------------------------------

// A closed-loop result put together by hand: the MAGICC Lab scenario and its plan, one pop-up
// detected by vehicle "2", one replan that gave plans[1] and one that failed.
SimulationResult hand_made_flight() {
  SimulationResult r;
  r.scenario = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  r.formulation = "decoupled";
  const TeamPlan plan = magicc_plan();
  r.plans = {{0.0, 0.0, plan}, {130.0, 137.5, plan}};
  int popup = -1;
  for (size_t j = 0; j < r.scenario.threats.size(); ++j)
    if (r.scenario.threats[j].id == "P1") popup = static_cast<int>(j);
  r.detections = {{130.0, popup, 1, 0.449}};
  ReplanEvent ok;
  ok.requested_time = 130.0, ok.applied_time = 137.5, ok.latency_s = 7.5, ok.threats = {popup}, ok.plan = 1;
  ok.planned_tot = plan.tot;
  ReplanEvent failed;
  failed.requested_time = 200.0, failed.applied_time = 200.0, failed.status = ReplanStatus::NoPlan;
  failed.threats = {popup}, failed.plan = -1, failed.planned_tot = kNaN, failed.message = "no candidate";
  r.replans = {ok, failed};
  for (const VehicleSpec& v : r.scenario.vehicles) {
    VehicleMetrics m;
    m.id = v.id;
    m.arrival_time = 400.0;
    r.vehicles.push_back(m);
    SimulationSample smp;
    smp.vehicle = static_cast<int>(r.vehicles.size()) - 1;
    smp.position = v.start;
    r.samples.push_back(smp);
  }
  return r;
}

// summary.json carries the map a figure needs without the scenario file: the field, every
// threat with how it becomes known, each vehicle's start, target and capture radius, each
// plan's trajectory, and which plan each replan gave.
TEST(SimulationJson, CarriesTheMapThePlansTrajectoriesAndWhichPlanEachReplanGave) {
  const SimulationResult r = hand_made_flight();
  const nlohmann::json j = nlohmann::json::parse(json_document_text(nlohmann::json(r)));
  EXPECT_EQ(j["field"], (nlohmann::json{{"x_min", 0.0}, {"y_min", 0.0}, {"x_max", 5.0}, {"y_max", 5.0}}));
  ASSERT_EQ(j["threats"].size(), r.scenario.threats.size());
  int popups = 0;
  for (const nlohmann::json& t : j["threats"]) {
    for (const char* key : {"id", "position", "strength", "lethal_radius", "detection"}) EXPECT_TRUE(t.contains(key)) << key;
    popups += t["detection"] == "sensor";
    EXPECT_FALSE(t.contains("detect_time")) << "only a scheduled pop-up has a detection time";
  }
  EXPECT_EQ(popups, 3);
  const nlohmann::json& t1 = j["threats"][0];
  EXPECT_EQ(t1["id"], "T1");
  EXPECT_EQ(t1["position"], (nlohmann::json{0.89, 0.37}));
  EXPECT_EQ(t1["lethal_radius"], 0.10);
  EXPECT_EQ(t1["detection"], "known");
  ASSERT_EQ(j["vehicles"].size(), 3u);
  const nlohmann::json& v1 = j["vehicles"][0];
  EXPECT_EQ(v1["id"], "1");
  EXPECT_EQ(v1["start"], (nlohmann::json{0.60, 3.90}));
  EXPECT_EQ(v1["target"], (nlohmann::json{4.00, 4.10}));
  EXPECT_EQ(v1["capture_radius"], 0.05);
  EXPECT_EQ(v1["sensor_range"], 0.45);
  for (const char* key : {"start_heading", "v_min", "v_max", "psi_dot_max", "arrival_time", "hits"})
    EXPECT_TRUE(v1.contains(key)) << key;
  // The replans: the one that succeeded names its plan, the failed one has none.
  ASSERT_EQ(j["replan_events"].size(), 2u);
  EXPECT_EQ(j["replan_events"][0]["plan"], 1);
  EXPECT_TRUE(j["replan_events"][1]["plan"].is_null());
  EXPECT_EQ(j["detections"][0]["threat"], "P1");
  EXPECT_EQ(j["detections"][0]["by"], "2");
  // Each plan's vehicles carry the trajectory to be flown, as a plan file has it.
  ASSERT_EQ(j["plans"].size(), 2u);
  const nlohmann::json& pv = j["plans"][1]["vehicles"][0];
  const Trajectory back = pv["trajectory"].get<Trajectory>();
  const Trajectory& flown = r.plans[1].plan.vehicles[0].trajectory;
  EXPECT_EQ(back.segments().size(), flown.segments().size());
  EXPECT_NEAR(back.length(), flown.length(), 1e-9 * flown.length());
  EXPECT_EQ(pv["waypoints"].size(), r.plans[1].plan.vehicles[0].waypoints.size());
  // What was there before is still there, unchanged in meaning.
  for (const char* key : {"scenario", "formulation", "latency", "planned_tot", "tot_spread_s", "all_arrived", "replans",
                          "replan_failures", "hits", "vehicles", "detections", "replan_events", "plans"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["replans"], 2);
}

// The data files of a simulation folder: the summary with the caller's extra fields, and the
// two tables with their headers.
TEST(SimulationCsv, DataFilesAreTheSummaryWithExtrasAndTheTwoTables) {
  const SimulationResult r = hand_made_flight();
  const auto files = simulation_data_files(r, {{"scenario_file", "x.yaml"}, {"case", "abc"}});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].first, "summary.json");
  EXPECT_EQ(files[1].first, "trajectory.csv");
  EXPECT_EQ(files[2].first, "events.csv");
  const nlohmann::json j = nlohmann::json::parse(files[0].second);
  EXPECT_EQ(j["scenario_file"], "x.yaml");
  EXPECT_EQ(j["case"], "abc");
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_EQ(files[1].second.rfind("time,vehicle,x,y,heading,speed,desired_x,desired_y,range_to_target,in_latency\n", 0), 0u);
  EXPECT_EQ(std::count(files[1].second.begin(), files[1].second.end(), '\n'), 4);  // header + one sample per vehicle
  EXPECT_EQ(files[2].second.rfind("time,type,vehicle,threat,planner_ms,latency_s,detail\n", 0), 0u);
  EXPECT_NE(files[2].second.find(",detection,2,P1,"), std::string::npos) << files[2].second;
  EXPECT_NE(files[2].second.find(",plan_applied,,P1,"), std::string::npos) << files[2].second;
}

// A plan's properties keep their types through JSON, team and vehicle ones alike; a plan
// written before them reads back without them.
TEST(PlanJson, PropertiesRoundTripWithTheirTypes) {
  TeamPlan plan = magicc_plan();
  plan.properties.set("combinations", 2.56e10);
  plan.properties.set("search_nodes", 412LL);
  plan.properties.set("common_tot", false);
  plan.properties.set("protocol", std::string("flooding"));
  plan.properties.set("unknown_s", std::numeric_limits<double>::quiet_NaN());
  plan.properties.set("whole", 3.0);  // a Real that happens to be whole stays a Real
  plan.agreement_s = 0.125;
  plan.vehicles[1].adopted = false;
  plan.vehicles[1].properties.set("adopted_round", 7LL);
  plan.timing.search_ms = 3.25;
  nlohmann::json doc = nlohmann::json(plan);
  const TeamPlan back = doc.get<TeamPlan>();
  EXPECT_EQ(back.properties.real("combinations"), 2.56e10);
  EXPECT_EQ(back.properties.count("search_nodes"), 412);
  EXPECT_EQ(back.properties.flag("common_tot"), false);
  EXPECT_EQ(back.properties.text("protocol"), "flooding");
  ASSERT_TRUE(back.properties.real("unknown_s"));
  EXPECT_TRUE(std::isnan(*back.properties.real("unknown_s")));
  EXPECT_EQ(back.properties.real("whole"), 3.0);
  EXPECT_EQ(back.properties.items().size(), plan.properties.items().size());
  EXPECT_EQ(back.agreement_s, 0.125);
  EXPECT_TRUE(back.vehicles[0].adopted);
  EXPECT_FALSE(back.vehicles[1].adopted);
  EXPECT_EQ(back.vehicles[1].properties.count("adopted_round"), 7);
  EXPECT_TRUE(back.vehicles[0].properties.empty());
  EXPECT_EQ(back.timing.search_ms, 3.25);

  doc.erase("properties");
  doc.erase("agreement_s");
  doc["timing_ms"].erase("search");
  const TeamPlan old = doc.get<TeamPlan>();
  EXPECT_TRUE(old.properties.empty());
  EXPECT_EQ(old.agreement_s, 0.0);
  EXPECT_TRUE(std::isnan(old.timing.search_ms));
}

TEST(PlanJson, RejectsAMalformedInterval) {
  EXPECT_THROW(nlohmann::json::parse(R"([1, "infinite"])").get<Interval>(), std::invalid_argument);
  EXPECT_THROW(nlohmann::json::parse(R"([1])").get<Interval>(), std::invalid_argument);
}

// --- Case records -------------------------------------------------------------------------

TEST(RunRecordJson, RoundTripGivesBackTheRecordWithMissingAndInfiniteValues) {
  CaseRecord r;
  r.id = "0123456789abcdef";
  r.index = 7;
  r.formulation = "decoupled";
  r.params = {{"simulation.speed_scale", "3"}, {"planner.k", "0.5"}, {"weights.w_T", "1e-3"},
              {"simulation.latency", "fixed"}, {"x", "-12"}};
  r.mc_seed = 4;
  r.seed = 4000000000u;
  r.ok = true;
  r.notes = "a \"quoted\" note,\nover two lines";
  r.metrics = {{"team_cost", 12.5}, {"tot_spread_s", kNaN}, {"min_threat_distance", kInf}};
  r.vehicles = {{"V1", {{"tot_s", 10.0}, {"tot_error_s", kNaN}}}, {"V2", {{"tot_s", 11.0}, {"tot_error_s", 0.25}}}};
  r.wall_s = 0.125;
  r.finished = "2026-12-16T16:04:18Z";

  const std::string line = record_to_json_line(r);
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_EQ(j.at("schema_version"), kSchemaVersion);
  EXPECT_EQ(j.at("cti_version"), cti_version());
  EXPECT_EQ(j["params"]["simulation.speed_scale"], 3);  // numbers stay numbers
  EXPECT_EQ(j["params"]["planner.k"], 0.5);
  EXPECT_EQ(j["metrics"]["min_threat_distance"], "inf");
  EXPECT_TRUE(j["metrics"]["tot_spread_s"].is_null());

  const CaseRecord b = record_from_json(line);
  EXPECT_EQ(b.id, r.id);
  EXPECT_EQ(b.index, r.index);
  EXPECT_EQ(b.formulation, r.formulation);
  std::map<std::string, std::string> pa(r.params.begin(), r.params.end()), pb(b.params.begin(), b.params.end());
  EXPECT_EQ(pb, pa) << "parameter texts survive the round trip";
  EXPECT_EQ(b.mc_seed, r.mc_seed);
  EXPECT_EQ(b.seed, r.seed);
  EXPECT_EQ(b.ok, r.ok);
  EXPECT_EQ(b.error, r.error);
  EXPECT_EQ(b.notes, r.notes);
  ASSERT_EQ(b.metrics.size(), r.metrics.size());
  EXPECT_EQ(b.metrics.at("team_cost"), 12.5);
  EXPECT_TRUE(std::isnan(b.metrics.at("tot_spread_s")));
  EXPECT_EQ(b.metrics.at("min_threat_distance"), kInf);
  ASSERT_EQ(b.vehicles.size(), 2u);
  EXPECT_EQ(b.vehicles[0].first, "V1");
  EXPECT_TRUE(std::isnan(b.vehicles[0].second.at("tot_error_s")));
  EXPECT_EQ(b.vehicles[1].second.at("tot_error_s"), 0.25);
  EXPECT_EQ(b.wall_s, r.wall_s);
  EXPECT_EQ(b.finished, r.finished);

  CaseRecord failed = r;
  failed.ok = false;
  failed.error = "planning failed: no common TOT";
  const CaseRecord fb = record_from_json(record_to_json_line(failed));
  EXPECT_FALSE(fb.ok);
  EXPECT_FALSE(fb.not_run);
  EXPECT_EQ(fb.error, failed.error);

  // A case the planner declined keeps its status and the size of the search it declined.
  CaseRecord declined = failed;
  declined.not_run = true;
  declined.error = "not run: centralized-enum: ... more than max_combinations = 5";
  declined.metrics = {{"combinations", 2.56e10}};
  declined.vehicles.clear();
  const std::string dline = record_to_json_line(declined);
  EXPECT_EQ(nlohmann::json::parse(dline).at("status"), "not_run");
  const CaseRecord db = record_from_json(dline);
  EXPECT_FALSE(db.ok);
  EXPECT_TRUE(db.not_run);
  EXPECT_EQ(db.error, declined.error);
  EXPECT_EQ(db.metrics.at("combinations"), 2.56e10);
}

TEST(RunRecordJson, RejectsTextThatIsNoRecord) {
  EXPECT_THROW(record_from_json("{\"case\": \"x\""), std::invalid_argument);
  EXPECT_THROW(record_from_json("[1, 2]"), std::invalid_argument);
  EXPECT_THROW(record_from_json(R"({"case": "x"})"), std::invalid_argument);
  EXPECT_THROW(record_from_json(R"({"case": "x", "status": "ok", "metrics": {"a": "lots"}})"), std::invalid_argument);
  EXPECT_THROW(record_from_json(R"({"case": "x", "status": "ok", "mc_seed": "one"})"), std::invalid_argument);
  // A record of an earlier cti (no schema_version) is read; one of a newer schema is not.
  EXPECT_EQ(record_from_json(R"({"case": "x", "status": "ok", "metrics": {"a": null}})").id, "x");
  const std::string newer = R"({"case": "x", "status": "ok", "schema_version": )" + std::to_string(kSchemaVersion + 1) + "}";
  EXPECT_THROW(record_from_json(newer), std::invalid_argument);
}

// --- CSV ----------------------------------------------------------------------------------

TEST(CsvField, QuotesAsRfc4180Says) {
  EXPECT_EQ(csv_field("plain text"), "plain text");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\rhere"), "\"cr\rhere\"");
  EXPECT_EQ(csv_field("\""), "\"\"\"\"");
}

// --- Numbers as text ----------------------------------------------------------------------

TEST(ParseNumber, ReadsTheWholeTextAsAFiniteNumberOrNothing) {
  EXPECT_EQ(parse_number("1.5"), 1.5);
  EXPECT_EQ(parse_number("-2e3"), -2000.0);
  EXPECT_EQ(parse_number("+7"), 7.0);
  EXPECT_EQ(parse_number("1e-400"), 0.0) << "an underflow is a (tiny) number";
  for (const char* bad : {"", " 2", "2 ", "1.5m", "1,5", "abc", "nan", "NaN", "inf", "-inf", "infinity", "1e400",
                          "-1e400", "0x10", "1e", "--1"})
    EXPECT_FALSE(parse_number(bad).has_value()) << "'" << bad << "'";
}

// --- Name suggestions ---------------------------------------------------------------------

TEST(NearestName, SuggestsOnlyCloseNames) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  const std::vector<std::string> known = {"team_cost", "tot_s", "tot_spread_s"};
  EXPECT_EQ(nearest_name("tot_sprad_s", known, 3), "tot_spread_s");
  EXPECT_EQ(nearest_name("team_cots", known, 3), "team_cost");
  EXPECT_EQ(nearest_name("completely_else", known, 3), "");
  EXPECT_EQ(nearest_name("x", {}, 3), "");
}

// --- Time stamps and the standard output --------------------------------------------------

TEST(UtcNow, IsIso8601InUtc) {
  EXPECT_TRUE(std::regex_match(utc_now(), std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)"))) << utc_now();
}

TEST(WriteFileAtomic, DashWritesToTheStandardOutputAndNoFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(CTI_BINARY_DIR) / "test_records_tmp";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  std::ostringstream out;
  write_file_atomic("-", "{\"a\": 1}\n", &out);
  fs::current_path(old);
  EXPECT_EQ(out.str(), "{\"a\": 1}\n");
  EXPECT_TRUE(fs::is_empty(dir)) << "no file named '-' or temporary left";
}

TEST(JsonToStdout, PlanJsonDashPutsOnlyTheJsonOnStdoutAndTheTextOnStderr) {
  std::ostringstream out, err;
  PlanArgs a;
  a.scenario = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml";
  a.json_out = "-";
  ASSERT_EQ(cmd_plan(a, CommandIo{out, err}), kExitOk) << err.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());  // throws if anything else is there
  EXPECT_EQ(j.at("schema_version"), kSchemaVersion);
  EXPECT_EQ(j.at("formulation"), "decoupled");
  // Loiter loops give every plan finite TOT intervals; the document's numbers are numbers.
  EXPECT_TRUE(j.at("feasible_tot").back().at(1).is_number()) << j.at("feasible_tot").dump();
  EXPECT_NEAR(j.at("tot").get<double>(), j.at("vehicles").at(0).at("tot").get<double>(), 1e-9 * j.at("tot").get<double>());
  EXPECT_NE(err.str().find("theta* ="), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find("wrote"), std::string::npos);
}

}  // namespace
}  // namespace cti
