#pragma once
// The colours every cti figure shares, from experiments/python/cti/figures/palette.json (the
// one definition; CMake compiles it in, the matplotlib figures read it, the replay page is
// given it). Starts are squares, targets stars, hits crosses in all of them.
#include <cstddef>
#include <string>
#include <vector>

namespace cti {

struct FigurePalette {
  std::vector<std::string> vehicles;  // cycled through by vehicle index
  std::vector<std::string> series;    // experiment charts' series
  std::string known_threat, popup, popup_edge, hit, failure, reference;
};

const FigurePalette& figure_palette();

// Vehicle i's colour: never a threat's.
const std::string& vehicle_color(size_t i);

}  // namespace cti
