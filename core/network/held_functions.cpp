#include "core/network/message_codec.hpp"
#include "core/network/held_functions.hpp"

namespace cti {

HeldFunctions::HeldFunctions(const CoordinationFunction& own, const std::vector<std::uint8_t>& own_message, int team_size)
    : team_size_(team_size) {
  bytes_[own.vehicle()] = own_message;
  functions_[own.vehicle()] = own;
}

bool HeldFunctions::add(const std::vector<std::uint8_t>& bytes) {
  CoordinationFunction f = decode_coordination_function(bytes);
  const int v = f.vehicle();
  if (v < 0 || v >= team_size_ || holds(v)) return false;
  bytes_[v] = bytes;
  functions_[v] = std::move(f);
  return true;
}

std::vector<int> HeldFunctions::vehicles() const {
  std::vector<int> out;
  for (const auto& [v, f] : functions_) out.push_back(v);
  return out;
}

std::vector<bool> HeldFunctions::mask() const {
  std::vector<bool> m(static_cast<size_t>(team_size_), false);
  for (const auto& [v, f] : functions_) m[static_cast<size_t>(v)] = true;
  return m;
}

double HeldFunctions::solve(const AgreementOptions& o) const {
  std::vector<CoordinationFunction> v;
  for (const auto& [i, f] : functions_) v.push_back(f);
  return solve_held(v, o);
}

}  // namespace cti
