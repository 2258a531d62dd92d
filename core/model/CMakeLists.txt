# The commit is read at build time, so a long-lived build folder never records a stale one.
set(build_info ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(cti_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${build_info}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${build_info} VERBATIM)

# The YAML tree and its readers are for cti's own files (scenarios, experiments): not installed,
# so that libyaml stays out of the public headers.
cti_add_library(model INSTALL INTERNAL_HEADERS yaml_document.hpp yaml_fields.hpp scenario_warnings.hpp
  SOURCES deadline.cpp geometry.cpp interrupt.cpp formulation_setting.cpp nearest_name.cpp number_text.cpp random_scenario.cpp
          scenario.cpp scenario_io.cpp scenario_warnings.cpp yaml_document.cpp yaml_fields.cpp ${build_info}
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::LIBYAML fmt::fmt)
add_dependencies(cti_model cti_build_info)
