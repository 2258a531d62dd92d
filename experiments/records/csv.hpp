#pragma once
// CSV text as RFC 4180 defines it, for the tables cti writes (results.csv, trajectory.csv,
// events.csv).
#include <string>

namespace cti {

// One field: as it is when it holds no comma, double quote, CR or LF; otherwise in double
// quotes with each double quote doubled (line breaks are kept, inside the quotes).
std::string csv_field(const std::string& s);

}  // namespace cti
