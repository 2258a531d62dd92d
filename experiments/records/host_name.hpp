#pragma once
// The machine named in result files (summary.md, manifest.json) and in an MPI run's messages.
#include <string>

namespace cti {

// This machine's host name, "unknown" when the system does not say.
std::string host_name();

}  // namespace cti
