#pragma once
// Whether the threat term of the cost can matter at all: a check a scenario's weights are
// put through before planning, since weights tuned at one scale make exposure (a length^-3)
// vanish at another without any error.
#include <vector>

#include "core/model/input_warning.hpp"
#include "core/model/scenario.hpp"

namespace cti {

// A warning at weights.w_T when, for every vehicle, w_T times the exposure of the straight
// line from its start to its target (every threat, pop-ups included) is below 1e-6 of the
// length terms (w_L + w_F) times its length: the line passes the threats as closely as a path
// can be expected to, so the threats could not change any plan noticeably. Likewise when the
// threat term is certainly more than 1e6 times the length terms on every path inside the field
// (a lower bound on exposure from each threat's farthest field corner), so that w_L and w_F could
// not. None when the length terms are 0 or w_T is 0 on purpose.
std::vector<InputWarning> cost_balance_warnings(const Scenario& s);

// The reader's warnings and these, on the scenario.
void add_cost_balance_warnings(Scenario& s);

}  // namespace cti
