#include "experiments/records/host_name.hpp"

#include <unistd.h>

namespace cti {

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace cti
