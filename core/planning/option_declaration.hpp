#pragma once
// One named, typed option a formulation declares (OMPL-style parameters settable by name):
// its type, default, allowed range or values and a one-line documentation. Values are given
// as text (a scenario file's scalar, a `--set` override) and parsed here, so every way of
// setting an option reports a bad value the same way.
#include <string>
#include <variant>
#include <vector>

namespace cti {

enum class OptionType { Bool, Int, Double, Choice };
const char* to_string(OptionType t);

// bool, int (as long long), double or the chosen string of a Choice.
using OptionValue = std::variant<bool, long long, double, std::string>;

struct OptionDeclaration {
  std::string name;
  OptionType type = OptionType::Bool;
  OptionValue default_value = false;
  double min = 0.0, max = 0.0;       // Int and Double: the closed range of allowed values
  std::vector<std::string> choices;  // Choice: the allowed values
  std::string doc;

  static OptionDeclaration boolean(std::string name, bool default_value, std::string doc);
  static OptionDeclaration integer(std::string name, long long default_value, long long min,
                                   long long max, std::string doc);
  static OptionDeclaration real(std::string name, double default_value, double min, double max,
                                std::string doc);
  static OptionDeclaration choice(std::string name, std::string default_value,
                                  std::vector<std::string> choices, std::string doc);

  // Parses `text` into a value of this option's type and checks it is allowed; throws
  // std::invalid_argument saying what is wrong with the text (not naming the option: the
  // caller knows where the text came from).
  OptionValue parse(const std::string& text) const;
  // Whether `value` has this option's type and is allowed (`why` says why not).
  bool accepts(const OptionValue& value, std::string* why) const;
  // The declaration is consistent: a name, a range or choices, a default it accepts.
  bool IsValid(std::string* why) const;

  std::string range_text() const;  // "[1, 64]", "one of a, b, c", "true or false"
};

// The text of a value as a file would give it ("true", "300", "1e-08", "golden").
std::string option_value_text(const OptionValue& value);

}  // namespace cti
