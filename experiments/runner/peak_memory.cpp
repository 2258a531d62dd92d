#include "experiments/runner/peak_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cti {

namespace {

std::optional<double> status_field_mb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) != 0) continue;
    std::istringstream fields(line.substr(field.size() + 1));
    double kib = 0.0;
    if (fields >> kib) return kib * 1024.0 / 1e6;
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> resident_mb() { return status_field_mb("VmRSS"); }
std::optional<double> peak_resident_mb() { return status_field_mb("VmHWM"); }

bool reset_peak_resident() {
#if defined(__GLIBC__)
  // Freed heap that malloc keeps would let a case grow without raising the resident size.
  malloc_trim(0);
#endif
  std::ofstream out("/proc/self/clear_refs");
  if (!out) return false;
  out << "5";  // "5": reset the peak resident size (Linux >= 4.0)
  out.flush();
  return static_cast<bool>(out);
}

}  // namespace cti
