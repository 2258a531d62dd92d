#pragma once
// The times recorded in result files.
#include <string>

namespace cti {

// The current time in UTC, ISO 8601 to the second: "2026-12-16T16:04:18Z".
std::string utc_now();

}  // namespace cti
