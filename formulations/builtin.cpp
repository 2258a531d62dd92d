#include "formulations/builtin.hpp"

#include <memory>

#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"

namespace cti {

namespace {

// F's name, options, factory and plan properties all come from F: the registry writes none of them again.
template <class F>
void add(FormulationRegistry& r, std::string summary) {
  r.add(F::kName, std::move(summary), F::Options::table().declarations(),
        [](const OptionValues& v) { return std::make_unique<F>(F::Options::table().from(v)); },
        F::plan_properties());
}

}  // namespace

const FormulationRegistry& builtin_formulations() {
  static const FormulationRegistry registry = [] {
    FormulationRegistry r;
    add<DecoupledFormulation>(r, "coordination functions: each vehicle sends phi_i(theta), the team minimises their sum");
    add<CentralizedEnumFormulation>(r, "one planner, every combination of candidate paths, Ipopt for the TOT and speeds");
    add<CentralizedTrajectoryFormulation>(
        r, "one planner, Ipopt over all waypoints, speeds and the TOT, from the decoupled plan");
    add<IndependentFormulation>(r, "no coordination: each vehicle flies its cheapest path at its reference speed");
    return r;
  }();
  return registry;
}

}  // namespace cti
