#include "core/planning/option_values.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace cti {

OptionValues::OptionValues(std::vector<OptionDeclaration> declarations)
    : declarations_(std::move(declarations)) {
  for (size_t i = 0; i < declarations_.size(); ++i) {
    std::string why;
    if (!declarations_[i].IsValid(&why)) throw std::invalid_argument(why);
    for (size_t j = 0; j < i; ++j)
      if (declarations_[j].name == declarations_[i].name)
        throw std::invalid_argument(fmt::format("option '{}' is declared twice", declarations_[i].name));
    values_.push_back(declarations_[i].default_value);
  }
}

size_t OptionValues::index_of(const std::string& name) const {
  for (size_t i = 0; i < declarations_.size(); ++i)
    if (declarations_[i].name == name) return i;
  std::string known;
  for (const OptionDeclaration& d : declarations_) known += (known.empty() ? "" : ", ") + d.name;
  throw std::invalid_argument(fmt::format("unknown option '{}' ({})", name,
                                          known.empty() ? "this formulation has no options"
                                                        : "known: " + known));
}

void OptionValues::set(const std::string& name, const std::string& text) {
  const size_t i = index_of(name);
  try {
    values_[i] = declarations_[i].parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("option '{}': {}", name, e.what()));
  }
}

const OptionValue& OptionValues::value(const std::string& name) const { return values_[index_of(name)]; }

namespace {
template <typename T>
const T& typed(const OptionValue& v, const std::string& name, const char* type) {
  if (const T* x = std::get_if<T>(&v)) return *x;
  throw std::invalid_argument(fmt::format("option '{}' is not of type {}", name, type));
}
}  // namespace

bool OptionValues::boolean(const std::string& name) const { return typed<bool>(value(name), name, "bool"); }
long long OptionValues::integer(const std::string& name) const {
  return typed<long long>(value(name), name, "int");
}
double OptionValues::real(const std::string& name) const { return typed<double>(value(name), name, "double"); }
const std::string& OptionValues::choice(const std::string& name) const {
  return typed<std::string>(value(name), name, "choice");
}

bool OptionValues::IsValid(std::string* why) const {
  for (size_t i = 0; i < declarations_.size(); ++i) {
    std::string bad;
    if (!declarations_[i].accepts(values_[i], &bad)) {
      if (why) *why = fmt::format("option '{}': {}", declarations_[i].name, bad);
      return false;
    }
  }
  return true;
}

}  // namespace cti
