// placeholder: being written (issue 6)
#include "experiments/compare_command.hpp"

#include <ostream>

namespace cti {
int cmd_compare(const CompareArgs&, CommandIo io) {
  io.err << "cti compare is not implemented yet\n";
  return kExitFailure;
}
}  // namespace cti
