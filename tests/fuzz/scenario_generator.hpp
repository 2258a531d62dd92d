#pragma once
// The fuzz harness's scenarios: valid-but-hard missions written as scenario YAML text (so the
// reader is exercised too), each reproducible from (seed, index) alone. Families:
//
//   collinear       threats on one line, exactly or within 1e-15..1e-9 (Voronoi edges parallel)
//   grid            a lattice of threats (co-circular quadruples: degenerate Voronoi vertices),
//                   starts and targets at cell centres
//   coincident      several threats at one point, on a vehicle's start-target line
//   border          threats, starts and targets on the field's edges and corners, just inside
//                   and just outside them
//   near_duplicate  pairs and clusters of threats 1e-15..1e-6 of the spacing apart
//   lethal_edge     starts and targets just outside lethal radii, overlapping lethal disks,
//                   headings straight at a threat, clearance margins
//   tight_speed     v_min == v_max or within 1e-12..1e-3, extension on and off, unequal
//                   distances that need loiter loops
//   turn_radius     turn radius from 0.02 to 3 times the threat spacing, headings away from
//                   the target
//   popup           sensor and scheduled pop-ups on the vehicles' way, at t = 0, latency
//   scale           fields from 1 m to 100 km (speeds scaled with them), far from the origin
//   extreme         extreme but finite values (coordinates near 1e300, v_max 1e300,
//                   psi_dot_max_deg 1e-300, huge time_limit or control_rate_hz, ...): exit 2
//                   or a finite plan
//   mixed           several of the above at once
//
// No library code: this file only builds text. Deterministic: the same (seed, index) gives
// the same text on every platform (own integer-to-double mapping, no <random> distributions).
#include <cstdint>
#include <string>
#include <vector>

namespace cti::fuzz {

struct GeneratorOptions {
  std::vector<std::string> families;  // empty: every family
  double time_budget_s = 0.0;         // > 0: written as planner.time_budget_s into every scenario
  // Without time_budget_s, this share of the scenarios gets a small random budget (1e-5 to
  // 0.1 s), so that running out of it is exercised too; such a case's outcome depends on the
  // machine's speed (budget or not), no other.
  double random_budget_share = 0.05;
};

struct GeneratedScenario {
  std::uint64_t seed = 0, index = 0;
  std::string family;
  std::string file;  // the name errors cite: "fuzz-SEED-INDEX.yaml"
  std::string yaml;
  // The simulation section is sane and the driver may shorten the closed loop (lower the
  // control rate, cut the time limit) to keep it quick; false when the family puts extreme
  // values into the simulation section itself, which must then be flown as given.
  bool bound_simulation = true;
};

// The first line of a scenario whose simulation section must be flown as given (a YAML
// comment, so that a saved failure replays the same way: cti_fuzz --scenario FILE).
constexpr const char* kSimulationAsGiven = "# cti_fuzz: simulation as given";

const std::vector<std::string>& families();
bool is_family(const std::string& name);

GeneratedScenario generate_scenario(std::uint64_t seed, std::uint64_t index, const GeneratorOptions& options = {});

}  // namespace cti::fuzz
