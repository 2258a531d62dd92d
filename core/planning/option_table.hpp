#pragma once
// The one place an options struct declares what a user may set: each option once, bound to
// its member, with its range and documentation (OMPL's declareParam). The declarations the
// registry lists, the struct a factory builds from resolved values and the struct's range
// check are all derived from the table, so a name, a range or a default is written once.
//
//   static const OptionTable<MyOptions>& table() {
//     static const auto t = OptionTable<MyOptions>()
//         .integer("max_rounds", &MyOptions::max_rounds, 1, 1000, "network rounds ...")
//         .real("tol", &MyOptions::tol, 1e-14, 1e-2, "solver tolerance");
//     return t;
//   }
#include <fmt/format.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/planning/option_declaration.hpp"
#include "core/planning/option_values.hpp"

namespace cti {

template <class Options>
class OptionTable {
 public:
  using Get = std::function<OptionValue(const Options&)>;
  using Set = std::function<void(Options&, const OptionValue&)>;

  OptionTable& boolean(std::string name, bool Options::*member, std::string doc) {
    return bind(OptionDeclaration::boolean(std::move(name), false, std::move(doc)), member_get(member),
                member_set<bool, bool>(member));
  }
  template <class Int>
  OptionTable& integer(std::string name, Int Options::*member, long long min, long long max, std::string doc) {
    return bind(OptionDeclaration::integer(std::move(name), 0, min, max, std::move(doc)),
                [member](const Options& o) { return OptionValue(static_cast<long long>(o.*member)); },
                member_set<Int, long long>(member));
  }
  OptionTable& real(std::string name, double Options::*member, double min, double max, std::string doc) {
    return bind(OptionDeclaration::real(std::move(name), 0.0, min, max, std::move(doc)), member_get(member),
                member_set<double, double>(member));
  }
  // A choice between named values of any type (an enum, an optional): (text, value) pairs.
  template <class T>
  OptionTable& choice(std::string name, T Options::*member, std::vector<std::pair<std::string, T>> values,
                      std::string doc) {
    std::vector<std::string> texts;
    for (const auto& [text, value] : values) texts.push_back(text);
    const std::string shown = name;
    const std::string first = texts.front();  // replaced by the struct's default in declarations()
    OptionDeclaration declaration = OptionDeclaration::choice(std::move(name), first, std::move(texts), std::move(doc));
    return bind(std::move(declaration),
                [member, values, shown](const Options& o) -> OptionValue {
                  for (const auto& [text, value] : values)
                    if (value == o.*member) return text;
                  throw std::logic_error(fmt::format("option '{}' holds a value it does not declare", shown));
                },
                [member, values](Options& o, const OptionValue& v) {
                  for (const auto& [text, value] : values)
                    if (text == std::get<std::string>(v)) o.*member = value;
                });
  }
  // An option kept somewhere a member pointer cannot reach (a nested solver option).
  OptionTable& custom(OptionDeclaration declaration, Get get, Set set) {
    return bind(std::move(declaration), std::move(get), std::move(set));
  }

  // Every option with its default taken from a default-constructed Options.
  std::vector<OptionDeclaration> declarations() const {
    const Options defaults{};
    std::vector<OptionDeclaration> out;
    for (const Binding& b : bindings_) {
      OptionDeclaration d = b.declaration;
      d.default_value = b.get(defaults);
      out.push_back(std::move(d));
    }
    return out;
  }
  // Options at their defaults with every declared option read from `values`.
  Options from(const OptionValues& values) const {
    Options o{};
    for (const Binding& b : bindings_) b.set(o, values.value(b.declaration.name));
    return o;
  }
  // Every declared option of `o` holds a value its declaration allows; `why` names the first
  // that does not, with its value.
  bool IsValid(const Options& o, std::string* why) const {
    for (const Binding& b : bindings_) {
      const OptionValue v = b.get(o);
      std::string bad;
      if (!b.declaration.accepts(v, &bad)) {
        if (why) *why = fmt::format("{} = {}: {}", b.declaration.name, option_value_text(v), bad);
        return false;
      }
    }
    return true;
  }

 private:
  struct Binding {
    OptionDeclaration declaration;
    Get get;
    Set set;
  };

  template <class T>
  static Get member_get(T Options::*member) {
    return [member](const Options& o) { return OptionValue(o.*member); };
  }
  template <class T, class Stored>
  static Set member_set(T Options::*member) {
    return [member](Options& o, const OptionValue& v) { o.*member = static_cast<T>(std::get<Stored>(v)); };
  }
  OptionTable& bind(OptionDeclaration declaration, Get get, Set set) {
    for (const Binding& b : bindings_)
      if (b.declaration.name == declaration.name)
        throw std::logic_error(fmt::format("option '{}' is declared twice", declaration.name));
    bindings_.push_back({std::move(declaration), std::move(get), std::move(set)});
    return *this;
  }

  std::vector<Binding> bindings_;
};

}  // namespace cti
