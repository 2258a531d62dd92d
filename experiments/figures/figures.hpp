#pragma once
// The figures cti writes: coordination functions (as in the paper's Figure 2) and maps.
#include <string>
#include <vector>

#include "core/model/scenario.hpp"
#include "experiments/figures/svg.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

// Each vehicle's phi_i over its feasible times, their sum over the team-feasible set, theta*.
std::string coordination_figure(const Scenario& s, const TeamPlan& plan);

// Threats (known, and pop-ups in their own colour), the road graph faint, candidate paths,
// chosen waypoint paths, smoothed trajectories, starts and targets.
std::string plan_map_figure(const Scenario& s, const TeamPlan& plan);

// Building blocks shared with the simulation figures.
SvgCanvas map_canvas(const Scenario& s, double size_px = 720);
void draw_threats(SvgCanvas& c, const Scenario& s, const std::vector<bool>& popup_known = {});
void draw_endpoints(SvgCanvas& c, const Scenario& s);
std::vector<Vec2> sample_trajectory(const Trajectory& t, int points_per_metre_px, double scale);

}  // namespace cti
