#include "core/model/scenario.hpp"

namespace cti {

std::vector<Threat> Scenario::known_threats() const {
  std::vector<Threat> out;
  for (const Threat& t : threats)
    if (t.detection == Detection::Known) out.push_back(t);
  return out;
}

const VehicleSpec* Scenario::find_vehicle(const std::string& id) const {
  for (const VehicleSpec& v : vehicles)
    if (v.id == id) return &v;
  return nullptr;
}

const char* to_string(CornerTransition t) {
  switch (t) {
    case CornerTransition::Inscribed: return "inscribed";
    case CornerTransition::ThroughWaypoint: return "through_waypoint";
    case CornerTransition::LengthMatched: break;
  }
  return "length_matched";
}

}  // namespace cti
