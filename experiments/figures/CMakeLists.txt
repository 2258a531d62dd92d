# SVG figures of plans and closed-loop missions.

# The palette all figures share: its one definition is the Python package's palette.json.
set(palette_json ${PROJECT_SOURCE_DIR}/experiments/python/cti/figures/palette.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${palette_json})
file(READ ${palette_json} palette_text)
foreach(list vehicles series)
  string(JSON n LENGTH "${palette_text}" ${list})
  set(items "")
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON colour GET "${palette_text}" ${list} ${i})
    list(APPEND items "\"${colour}\"")
  endforeach()
  string(TOUPPER ${list} key)
  list(JOIN items ", " PALETTE_${key})
endforeach()
foreach(name known_threat popup popup_edge hit failure reference)
  string(TOUPPER ${name} key)
  string(JSON PALETTE_${key} GET "${palette_text}" ${name})
  if(NOT PALETTE_${key} MATCHES "^#[0-9A-Fa-f]+$")
    message(FATAL_ERROR "${palette_json}: ${name} is not a colour: ${PALETTE_${key}}")
  endif()
endforeach()
configure_file(palette.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/palette.cpp @ONLY)

cti_add_library(figures STATIC
  SOURCES svg.cpp figures.cpp simulation_figures.cpp ${CMAKE_CURRENT_BINARY_DIR}/palette.cpp
  PUBLIC cti::core
  PRIVATE cti::records fmt::fmt)
