#pragma once
// What the caller of a run calls its output folder, resume and force, for messages: the
// command line's flags, or the Python module's keyword arguments.
#include <string>

namespace cti {

struct RunArgumentNames {
  std::string out_dir = "--out", resume = "--resume", force = "--force";
};

}  // namespace cti
