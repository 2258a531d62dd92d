#include "experiments/records/run_record_json.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/model/number_text.hpp"
#include "experiments/records/json_document.hpp"

namespace cti {

namespace {

nlohmann::json param_to_json(const std::string& text) {
  const std::optional<double> v = parse_number(text);
  if (!v) return text;
  if (text.find_first_of(".eE") == std::string::npos && std::abs(*v) < 9e15) {
    const nlohmann::json i = static_cast<long long>(*v);
    if (i.dump() == text) return i;
  }
  const nlohmann::json d = *v;
  return d.dump() == text ? d : nlohmann::json(text);
}

std::string param_from_json(const nlohmann::json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

nlohmann::json numbers_to_json(const std::map<std::string, double>& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : m) j[k] = number_to_json(v);
  return j;
}

}  // namespace

void to_json(nlohmann::json& j, const CaseRecord& r) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : r.params) params[k] = param_to_json(v);
  nlohmann::json vehicles = nlohmann::json::array();
  for (const auto& [id, m] : r.vehicles) {
    nlohmann::json v = numbers_to_json(m);
    v["id"] = id;
    vehicles.push_back(v);
  }
  j = {{"case", r.id},
       {"index", r.index},
       {"formulation", r.formulation},
       {"params", params},
       {"mc_seed", r.mc_seed},
       {"seed", r.seed},
       {"status", r.ok ? "ok" : r.not_run ? "not_run" : "failed"},
       {"error", r.ok ? nlohmann::json(nullptr) : nlohmann::json(r.error)},
       {"metrics", numbers_to_json(r.metrics)},
       {"vehicles", vehicles},
       {"notes", r.notes},
       {"wall_s", r.wall_s},
       {"finished", r.finished}};
}

void from_json(const nlohmann::json& j, CaseRecord& r) {
  if (!j.is_object()) throw std::invalid_argument("not a JSON object");
  if (!j.contains("case") || !j["case"].is_string() || !j.contains("status"))
    throw std::invalid_argument("not a case record (no 'case' or 'status')");
  // Records written before the schema was versioned have none; a newer layout is not guessed at.
  if (j.contains("schema_version") &&
      !(j["schema_version"].is_number_integer() && j["schema_version"].get<int>() <= kSchemaVersion))
    throw std::invalid_argument("written by a newer cti (schema_version " + j["schema_version"].dump() +
                                ", this cti reads up to " + std::to_string(kSchemaVersion) + ")");
  try {
    r = CaseRecord{};
    r.id = j["case"].get<std::string>();
    r.index = j.value("index", size_t{0});
    r.formulation = j.value("formulation", std::string());
    if (j.contains("params") && j["params"].is_object())
      for (const auto& [k, v] : j["params"].items()) r.params.emplace_back(k, param_from_json(v));
    r.mc_seed = j.value("mc_seed", 0);
    r.seed = j.value("seed", 0u);
    r.ok = j["status"] == "ok";
    r.not_run = j["status"] == "not_run";
    if (j.contains("error") && j["error"].is_string()) r.error = j["error"].get<std::string>();
    r.notes = j.value("notes", std::string());
    if (j.contains("metrics") && j["metrics"].is_object())
      for (const auto& [k, v] : j["metrics"].items()) r.metrics[k] = number_from_json(v);
    if (j.contains("vehicles") && j["vehicles"].is_array())
      for (const auto& v : j["vehicles"]) {
        std::map<std::string, double> m;
        for (const auto& [k, x] : v.items())
          if (k != "id") m[k] = number_from_json(x);
        r.vehicles.emplace_back(v.value("id", std::string()), m);
      }
    r.wall_s = j.value("wall_s", 0.0);
    r.finished = j.value("finished", std::string());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("a field has the wrong type: ") + e.what());
  }
}

std::string record_to_json_line(const CaseRecord& r) { return json_document_text(nlohmann::json(r), -1); }

CaseRecord record_from_json(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument("not a JSON object");
  return j.get<CaseRecord>();
}

}  // namespace cti
