// placeholder: being written (issue 5)
#include "experiments/simulate_command.hpp"

#include <ostream>

namespace cti {
int cmd_simulate(const SimulateArgs&, CommandIo io) {
  io.err << "cti simulate is not implemented yet\n";
  return kExitFailure;
}
}  // namespace cti
