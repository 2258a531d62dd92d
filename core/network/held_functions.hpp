#pragma once
// The coordination functions a vehicle holds (its own and those it has received), with the
// bytes they came in, for the protocols that pass functions on (leader, flooding).
#include <cstdint>
#include <map>
#include <vector>

#include "core/network/agreement.hpp"

namespace cti {

class HeldFunctions {
 public:
  HeldFunctions(const CoordinationFunction& own, const std::vector<std::uint8_t>& own_message, int team_size);
  // Decodes a received function's bytes and keeps it; false when it was held already (or names
  // no vehicle of the team).
  bool add(const std::vector<std::uint8_t>& bytes);
  bool holds(int vehicle) const { return functions_.count(vehicle) > 0; }
  bool all() const { return static_cast<int>(functions_.size()) == team_size_; }
  const std::vector<std::uint8_t>& bytes(int vehicle) const { return bytes_.at(vehicle); }
  std::vector<int> vehicles() const;  // ascending
  std::vector<bool> mask() const;     // per vehicle of the team
  // theta* of the functions held (solve_held).
  double solve(const AgreementOptions& o) const;

 private:
  int team_size_ = 0;
  std::map<int, std::vector<std::uint8_t>> bytes_;
  std::map<int, CoordinationFunction> functions_;
};

}  // namespace cti
