#pragma once
// JSON views of the road graph and candidate paths, as `cti graph --json` and `cti paths
// --json` write them (numbers follow json_document.hpp).
#include <nlohmann/json.hpp>

#include "core/graph/candidate_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/scenario.hpp"

namespace cti {

// {"vertices": [[x, y], ...], "edges": [{"u", "v", "length", "exposure", "weight", "direct"}...],
//  "vehicles": [{"id", "start", "target"}...]}
nlohmann::json graph_to_json(const RoadGraph& g, const Scenario& s);
// {"vertices": [...], "waypoints": [...], "length", "exposure", "cost"}
nlohmann::json path_to_json(const CandidatePath& p);

}  // namespace cti
