#pragma once
// Case records as JSON: one object per line of runs.jsonl (numbers follow json_document.hpp).
//
// {"case", "index", "formulation", "params": {key path: value}, "mc_seed", "seed",
//  "status": "ok" | "failed" | "not_run" (the planner declined: its search exceeds a limit
//  it was given), "error" (null when ok), "metrics": {name: value},
//  "vehicles": [{"id", name: value...}], "notes", "wall_s", "finished",
//  "schema_version", "cti_version", "cti_commit"}
// A parameter value is a JSON number when its text is the number's own JSON text ("3",
// "0.5"), so that reading it back gives the same text; otherwise a string ("1e-3", "fixed").
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/records/run_record.hpp"

namespace cti {

void to_json(nlohmann::json& j, const CaseRecord& r);
// Throws std::invalid_argument when `j` is not a case record.
void from_json(const nlohmann::json& j, CaseRecord& r);

std::string record_to_json_line(const CaseRecord& r);  // one line, ending in '\n'
// Throws std::invalid_argument when the text is not a record.
CaseRecord record_from_json(const std::string& line);

}  // namespace cti
