#include "core/model/number_text.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace cti {

std::optional<double> parse_number(const std::string& text) {
  // strtod skips leading blanks itself; a number text has none.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  // Decimal only: strtod would also read hexadecimal ("0x1p4").
  if (text.find_first_of("xX") != std::string::npos) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  // An overflow reads as +-HUGE_VAL, an infinity; an underflow to zero or a denormal is kept.
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace cti
