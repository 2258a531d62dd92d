#include "core/planning/plan_properties.hpp"

#include <fmt/format.h>

namespace cti {

const char* to_string(PlanPropertyType t) {
  switch (t) {
    case PlanPropertyType::Count: return "count";
    case PlanPropertyType::Real: return "real";
    case PlanPropertyType::Flag: return "flag";
    case PlanPropertyType::Text: return "text";
  }
  return "real";
}

PlanPropertyType type_of(const PlanPropertyValue& v) {
  switch (v.index()) {
    case 0: return PlanPropertyType::Count;
    case 1: return PlanPropertyType::Real;
    case 2: return PlanPropertyType::Flag;
    default: return PlanPropertyType::Text;
  }
}

void PlanProperties::set(const std::string& name, PlanPropertyValue value) {
  for (auto& [n, v] : items_)
    if (n == name) {
      v = std::move(value);
      return;
    }
  items_.emplace_back(name, std::move(value));
}

const PlanPropertyValue* PlanProperties::find(const std::string& name) const {
  for (const auto& [n, v] : items_)
    if (n == name) return &v;
  return nullptr;
}

std::optional<double> PlanProperties::number(const std::string& name) const {
  const PlanPropertyValue* v = find(name);
  if (!v) return std::nullopt;
  if (const long long* c = std::get_if<long long>(v)) return static_cast<double>(*c);
  if (const double* x = std::get_if<double>(v)) return *x;
  if (const bool* b = std::get_if<bool>(v)) return *b ? 1.0 : 0.0;
  return std::nullopt;
}

namespace {
template <class T>
std::optional<T> typed(const PlanPropertyValue* v) {
  if (v)
    if (const T* x = std::get_if<T>(v)) return *x;
  return std::nullopt;
}
}  // namespace

std::optional<long long> PlanProperties::count(const std::string& name) const { return typed<long long>(find(name)); }
std::optional<double> PlanProperties::real(const std::string& name) const { return typed<double>(find(name)); }
std::optional<bool> PlanProperties::flag(const std::string& name) const { return typed<bool>(find(name)); }
std::optional<std::string> PlanProperties::text(const std::string& name) const {
  return typed<std::string>(find(name));
}

std::string property_value_text(const PlanPropertyValue& v) {
  if (const long long* c = std::get_if<long long>(&v)) return std::to_string(*c);
  if (const double* x = std::get_if<double>(&v)) return fmt::format("{:.6g}", *x);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

}  // namespace cti
