# Mission replays: one self-contained HTML page per closed-loop mission. The page's files in
# web/ are compiled in (replay_assets.cpp, generated here; editing them re-runs CMake).
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${web}/replay.html ${web}/replay.css ${web}/replay.js)
file(READ ${web}/replay.html REPLAY_HTML)
file(READ ${web}/replay.css REPLAY_CSS)
file(READ ${web}/replay.js REPLAY_JS)
foreach(text REPLAY_HTML REPLAY_CSS REPLAY_JS)
  string(FIND "${${text}}" ")cti_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "experiments/replay/web: ${text} contains the raw-string delimiter )cti_asset\"")
  endif()
endforeach()
configure_file(replay_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp @ONLY)

cti_add_library(replay STATIC
  SOURCES track_codec.cpp replay_data.cpp replay_html.cpp ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp
  PUBLIC cti::core nlohmann_json::nlohmann_json
  PRIVATE cti::records cti::figures)
