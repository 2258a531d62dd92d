#pragma once
// What a formulation reports about how it made a plan, beyond what every plan has: named,
// typed values (OMPL's planner progress properties). A formulation declares the properties it
// can report (name, type, unit, description); the records, metrics, CLI and Python read them
// by name without knowing which formulation made the plan.
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace cti {

enum class PlanPropertyType { Count, Real, Flag, Text };
const char* to_string(PlanPropertyType t);

// A Count (long long), a Real (double), a Flag (bool) or a Text (string).
using PlanPropertyValue = std::variant<long long, double, bool, std::string>;
PlanPropertyType type_of(const PlanPropertyValue& v);

struct PlanPropertyDeclaration {
  std::string name;         // e.g. "agreement_rounds"; team metrics take the same name
  PlanPropertyType type = PlanPropertyType::Real;
  std::string unit;         // "s", "bytes" or "" (a count, a share, a flag)
  std::string label;        // what an axis calls it, without the unit: "Network rounds to agree"
  std::string description;
  bool per_vehicle = false;  // each VehiclePlan's rather than the TeamPlan's
};

class PlanProperties {
 public:
  void set(const std::string& name, PlanPropertyValue value);  // adds or replaces
  const PlanPropertyValue* find(const std::string& name) const;
  // A Count, Real or Flag (1 or 0) as a number; nullopt for a Text or a name not set.
  std::optional<double> number(const std::string& name) const;
  // nullopt unless `name` is set with that type.
  std::optional<long long> count(const std::string& name) const;
  std::optional<double> real(const std::string& name) const;
  std::optional<bool> flag(const std::string& name) const;
  std::optional<std::string> text(const std::string& name) const;

  const std::vector<std::pair<std::string, PlanPropertyValue>>& items() const { return items_; }
  bool empty() const { return items_.empty(); }

 private:
  std::vector<std::pair<std::string, PlanPropertyValue>> items_;  // in the order first set
};

// "12", "0.25", "true", "text": as the CLI prints a value.
std::string property_value_text(const PlanPropertyValue& v);

}  // namespace cti
