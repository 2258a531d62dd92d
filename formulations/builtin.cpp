#include "formulations/builtin.hpp"

#include <memory>

#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"

namespace cti {

const FormulationRegistry& builtin_formulations() {
  static const FormulationRegistry registry = [] {
    FormulationRegistry r;
    r.add("decoupled",
          "coordination functions: each vehicle sends phi_i(theta), the team minimises their sum",
          DecoupledOptions::declarations(), [](const OptionValues& v) {
            return std::make_unique<DecoupledFormulation>(DecoupledOptions::from(v));
          });
    r.add("independent",
          "no coordination: each vehicle flies its cheapest path at its reference speed", {},
          [](const OptionValues&) { return std::make_unique<IndependentFormulation>(); });
    r.add("centralized-enum",
          "one planner, every combination of candidate paths, Ipopt for the TOT and speeds",
          CentralizedEnumOptions::declarations(), [](const OptionValues& v) {
            return std::make_unique<CentralizedEnumFormulation>(CentralizedEnumOptions::from(v));
          });
    r.add("centralized-trajectory",
          "one planner, Ipopt over all waypoints, speeds and the TOT, from the decoupled plan",
          CentralizedTrajectoryOptions::declarations(), [](const OptionValues& v) {
            return std::make_unique<CentralizedTrajectoryFormulation>(
                CentralizedTrajectoryOptions::from(v));
          });
    return r;
  }();
  return registry;
}

}  // namespace cti
