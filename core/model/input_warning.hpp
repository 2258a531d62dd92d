#pragma once
// A value in a user's input file that is valid but probably a mistake (degrees in a radian
// key, a pop-up no vehicle can see): named like an InputError, reported, not thrown.
#include <string>

#include "core/model/input_error.hpp"

namespace cti {

struct InputWarning {
  std::string file;
  int line = 0;  // 1-based; 0 when unknown
  std::string key;
  std::string problem;

  // "file:line: key: problem", as an InputError reads.
  std::string text() const { return input_message(file, line, key, problem); }
};

}  // namespace cti
