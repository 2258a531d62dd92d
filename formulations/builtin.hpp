#pragma once
// The registry of every formulation cti ships.
#include "core/planning/formulation_registry.hpp"

namespace cti {

const FormulationRegistry& builtin_formulations();

}  // namespace cti
