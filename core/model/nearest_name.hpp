#pragma once
// "Did you mean ...?" suggestions for misspelt keys and names.
#include <cstddef>
#include <string>
#include <vector>

namespace cti {

// Levenshtein distance: insertions, deletions and substitutions of one character.
size_t edit_distance(const std::string& a, const std::string& b);

// The first of `known` closest to `name` and fewer than `max_distance` edits from it, or ""
// when none is that close.
std::string nearest_name(const std::string& name, const std::vector<std::string>& known, size_t max_distance);

}  // namespace cti
