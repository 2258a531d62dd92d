#pragma once
// A mission replay as one self-contained HTML page (replay.html): the page's script and style
// are inline and its data (replay_data.hpp) is embedded, so it opens from the file system in
// any browser, with no network and no server.
#include <nlohmann/json.hpp>
#include <string>

#include "core/simulation/simulator.hpp"

namespace cti {

// `extra` (scenario file, experiment, case) is shown in the page and kept under "source".
// The page's file name in an output folder (cti simulate --out, a cti run case's flight).
inline constexpr const char* kReplayFileName = "replay.html";

std::string replay_html(const SimulationResult& r, const nlohmann::json& extra = nlohmann::json::object());

// The page for an already built replay_data document.
std::string replay_html_from_data(const nlohmann::json& data);

}  // namespace cti
