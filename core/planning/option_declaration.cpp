#include "core/planning/option_declaration.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace cti {

const char* to_string(OptionType t) {
  switch (t) {
    case OptionType::Bool: return "bool";
    case OptionType::Int: return "int";
    case OptionType::Double: return "double";
    case OptionType::Choice: return "choice";
  }
  return "bool";
}

OptionDeclaration OptionDeclaration::boolean(std::string name, bool default_value, std::string doc) {
  OptionDeclaration d;
  d.name = std::move(name);
  d.type = OptionType::Bool;
  d.default_value = default_value;
  d.doc = std::move(doc);
  return d;
}

OptionDeclaration OptionDeclaration::integer(std::string name, long long default_value,
                                             long long min, long long max, std::string doc) {
  OptionDeclaration d;
  d.name = std::move(name);
  d.type = OptionType::Int;
  d.default_value = default_value;
  d.min = static_cast<double>(min);
  d.max = static_cast<double>(max);
  d.doc = std::move(doc);
  return d;
}

OptionDeclaration OptionDeclaration::real(std::string name, double default_value, double min,
                                          double max, std::string doc) {
  OptionDeclaration d;
  d.name = std::move(name);
  d.type = OptionType::Double;
  d.default_value = default_value;
  d.min = min;
  d.max = max;
  d.doc = std::move(doc);
  return d;
}

OptionDeclaration OptionDeclaration::choice(std::string name, std::string default_value,
                                            std::vector<std::string> choices, std::string doc) {
  OptionDeclaration d;
  d.name = std::move(name);
  d.type = OptionType::Choice;
  d.default_value = std::move(default_value);
  d.choices = std::move(choices);
  d.doc = std::move(doc);
  return d;
}

std::string option_value_text(const OptionValue& value) {
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const long long* i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const double* x = std::get_if<double>(&value)) return fmt::format("{:g}", *x);
  return std::get<std::string>(value);
}

std::string OptionDeclaration::range_text() const {
  switch (type) {
    case OptionType::Bool: return "true or false";
    case OptionType::Int:
      return fmt::format("[{}, {}]", static_cast<long long>(min), static_cast<long long>(max));
    case OptionType::Double: return fmt::format("[{:g}, {:g}]", min, max);
    case OptionType::Choice: {
      std::string t = "one of ";
      for (size_t i = 0; i < choices.size(); ++i) t += (i ? ", " : "") + choices[i];
      return t;
    }
  }
  return "";
}

bool OptionDeclaration::accepts(const OptionValue& value, std::string* why) const {
  auto no = [why](std::string text) {
    if (why) *why = std::move(text);
    return false;
  };
  switch (type) {
    case OptionType::Bool:
      if (!std::holds_alternative<bool>(value)) return no("expected true or false");
      return true;
    case OptionType::Int: {
      const long long* i = std::get_if<long long>(&value);
      if (!i) return no("expected an integer");
      if (static_cast<double>(*i) < min || static_cast<double>(*i) > max)
        return no(fmt::format("{} is outside the allowed range {}", *i, range_text()));
      return true;
    }
    case OptionType::Double: {
      const double* x = std::get_if<double>(&value);
      if (!x) return no("expected a number");
      if (!std::isfinite(*x)) return no("must be finite");
      if (*x < min || *x > max)
        return no(fmt::format("{:g} is outside the allowed range {}", *x, range_text()));
      return true;
    }
    case OptionType::Choice: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return no("expected " + range_text());
      for (const std::string& c : choices)
        if (c == *s) return true;
      return no(fmt::format("'{}' is not {}", *s, range_text()));
    }
  }
  return no("unknown option type");
}

OptionValue OptionDeclaration::parse(const std::string& text) const {
  OptionValue v;
  switch (type) {
    case OptionType::Bool:
      if (text == "true") v = true;
      else if (text == "false") v = false;
      else throw std::invalid_argument(fmt::format("expected true or false, got '{}'", text));
      break;
    case OptionType::Int: {
      char* end = nullptr;
      errno = 0;
      const long long i = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw std::invalid_argument(fmt::format("expected an integer, got '{}'", text));
      v = i;
      break;
    }
    case OptionType::Double: {
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size())
        throw std::invalid_argument(fmt::format("expected a number, got '{}'", text));
      v = x;
      break;
    }
    case OptionType::Choice: v = text; break;
  }
  std::string why;
  if (!accepts(v, &why)) throw std::invalid_argument(why);
  return v;
}

bool OptionDeclaration::IsValid(std::string* why) const {
  auto no = [&](const std::string& text) {
    if (why) *why = fmt::format("option '{}': {}", name, text);
    return false;
  };
  if (name.empty()) return no("has no name");
  if (doc.empty()) return no("has no documentation");
  if ((type == OptionType::Int || type == OptionType::Double) && !(min <= max))
    return no("its range is empty");
  if (type == OptionType::Choice && choices.empty()) return no("has no choices");
  std::string bad;
  if (!accepts(default_value, &bad)) return no("its default is not allowed: " + bad);
  return true;
}

}  // namespace cti
