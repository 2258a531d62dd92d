#pragma once
// The resolved values of one formulation's declared options: every declared option starts at
// its default and can be set by name from text. What a formulation's factory reads.
#include <string>
#include <vector>

#include "core/planning/option_declaration.hpp"

namespace cti {

class OptionValues {
 public:
  OptionValues() = default;
  // Every option at its default. Throws std::invalid_argument for a declaration that is not
  // IsValid or a name declared twice.
  explicit OptionValues(std::vector<OptionDeclaration> declarations);

  // Parses `text` for option `name`; throws std::invalid_argument naming the option and the
  // problem (an unknown name lists the declared ones).
  void set(const std::string& name, const std::string& text);

  // Typed reads; throw std::invalid_argument for an undeclared name or the wrong type.
  bool boolean(const std::string& name) const;
  long long integer(const std::string& name) const;
  double real(const std::string& name) const;
  const std::string& choice(const std::string& name) const;

  const OptionValue& value(const std::string& name) const;
  const std::vector<OptionDeclaration>& declarations() const { return declarations_; }
  // Every value is allowed by its declaration.
  bool IsValid(std::string* why) const;

 private:
  size_t index_of(const std::string& name) const;
  std::vector<OptionDeclaration> declarations_;
  std::vector<OptionValue> values_;
};

}  // namespace cti
