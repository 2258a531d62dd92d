#pragma once
// Centralized continuous optimisation: Ipopt over all vehicles' waypoint positions jointly,
// their speeds and the common TOT, initialised from the decoupled plan.
#include "formulations/formulation.hpp"

namespace cti {

struct CentralizedTrajectoryOptions {
  int quadrature_points = 8;   // fixed Gauss-Legendre points per segment for the exposure
  int max_iterations = 300;
  bool IsValid(std::string* why) const;
};

class CentralizedTrajectoryFormulation : public Formulation {
 public:
  explicit CentralizedTrajectoryFormulation(CentralizedTrajectoryOptions o = {}) : options_(o) {}
  std::string name() const override { return "centralized-trajectory"; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  CentralizedTrajectoryOptions options_;
};

}  // namespace cti
