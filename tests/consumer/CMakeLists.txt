# A downstream project that uses cti as a package: scripts/check_install.sh builds it against
# an installed cti and runs it on a shipped scenario. With -DCTI_EMBED_SOURCE=<cti source>
# it embeds cti with add_subdirectory instead, and checks that cti leaves the parent's build
# type and options alone.
cmake_minimum_required(VERSION 3.22)
project(cti_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(CTI_EMBED_SOURCE)
  set(parent_build_type "${CMAKE_BUILD_TYPE}")
  add_subdirectory(${CTI_EMBED_SOURCE} cti)
  if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "${parent_build_type}")
    message(FATAL_ERROR "embedding cti changed the build type from '${parent_build_type}' to '${CMAKE_BUILD_TYPE}'")
  endif()
  if(CTI_BUILD_TESTS OR CTI_BUILD_BENCHMARKS)
    message(FATAL_ERROR "an embedded cti builds its tests or benchmarks by default")
  endif()
else()
  find_package(cti 0.2 REQUIRED)
endif()

add_executable(plan_scenario plan_scenario.cpp)
target_link_libraries(plan_scenario PRIVATE cti::core cti::formulations)
