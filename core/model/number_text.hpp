#pragma once
// The one strict reading of a number written as text (scenario and experiment values,
// command-line options, recorded parameters).
#include <optional>
#include <string>

namespace cti {

// The whole of `text` as a finite number: nothing for an empty text, leading or trailing
// characters that are not part of the number ("1.5 m", " 2"), hexadecimal, NaN, infinities and values that
// overflow a double.
std::optional<double> parse_number(const std::string& text);

}  // namespace cti
