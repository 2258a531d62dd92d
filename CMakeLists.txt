cmake_minimum_required(VERSION 3.22)
project(cti VERSION 0.2.0 DESCRIPTION "Cooperative target intercept planning and simulation" LANGUAGES CXX)

# Defaults only for a top-level build: a parent project that embeds cti with add_subdirectory
# keeps its own build type and options.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL is 35-190x slower unoptimised; Release is the only sensible default.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

option(CTI_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CTI_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(CTI_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(CTI_SHARED_LIBS "Build the cti libraries as shared libraries" ON)

# The Python module (experiments/python): on by default in a top-level build when the Python
# headers (python3-dev) and pybind11 (pybind11-dev) are found. The interpreter is Debian's
# /usr/bin/python3 where there is one, not the first python3 on PATH (a pyenv or conda one):
# the module is built for one interpreter's ABI and imports that interpreter's NumPy.
if(PROJECT_IS_TOP_LEVEL OR CTI_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the cti module is built for")
  endif()
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(cti_python_default OFF)
# An AddressSanitizer module would need the sanitizer runtime preloaded into the interpreter.
if(PROJECT_IS_TOP_LEVEL AND Python_FOUND AND pybind11_FOUND AND NOT CTI_SANITIZE)
  set(cti_python_default ON)
endif()
option(CTI_BUILD_PYTHON "Build the Python module cti (pybind11)" ${cti_python_default})
if(CTI_BUILD_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "CTI_BUILD_PYTHON needs the Python headers and pybind11 (Debian: python3-dev pybind11-dev)")
elseif(CTI_BUILD_PYTHON)
  message(STATUS "cti: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
elseif(PROJECT_IS_TOP_LEVEL AND NOT CTI_SANITIZE AND NOT (Python_FOUND AND pybind11_FOUND))
  message(STATUS "cti: no Python module (needs python3-dev and pybind11-dev)")
endif()

# MPI (Open MPI: libopenmpi-dev) lets `cti run` spread one experiment over the ranks of an
# mpirun or srun launch (experiments/cluster). Optional: on when found; without it `cti run`
# runs on one machine's cores.
# Only MPI's C interface is used (no C++ bindings), compiled as C++.
set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "cti uses MPI's C interface only")
find_package(MPI COMPONENTS CXX QUIET)
option(CTI_WITH_MPI "Build cti run for MPI launches (mpirun, srun)" ${MPI_CXX_FOUND})
if(CTI_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "CTI_WITH_MPI needs an MPI library (Debian: libopenmpi-dev openmpi-bin)")
elseif(CTI_WITH_MPI)
  message(STATUS "cti: MPI ${MPI_CXX_VERSION} (cti run across the ranks of mpirun or srun)")
  find_program(CTI_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CTI_WARNINGS -Wall -Wextra -Wpedantic)
if(CTI_SANITIZE)
  # float-cast-overflow is not part of "undefined": a double too large for its integer is
  # undefined behaviour all the same (GCC 12 drops the check at -O1 where it folds the cast, as
  # for static_cast<long>(std::ceil(x)); it keeps it elsewhere).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
find_program(CTI_CCACHE ccache)
if(CTI_CCACHE AND PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CTI_CCACHE})
endif()

# Installed libraries find each other, and the cti program finds them, next to themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# CGAL's config would otherwise warn about and override the build type.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
set(CGAL_DATA_DIR ".")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(CGAL REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)

# cti_add_library(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...] [INSTALL [INTERNAL_HEADERS h...]] [STATIC])
# One library of the layered package: target cti_NAME, alias cti::NAME. Its headers are
# included as "FOLDER/file.hpp" from the source tree, and from include/cti once installed.
function(cti_add_library name)
  cmake_parse_arguments(A "INSTALL;STATIC" "" "SOURCES;PUBLIC;PRIVATE;INTERNAL_HEADERS" ${ARGN})
  if(CTI_SHARED_LIBS AND NOT A_STATIC)
    add_library(cti_${name} SHARED ${A_SOURCES})
  else()
    add_library(cti_${name} STATIC ${A_SOURCES})
  endif()
  add_library(cti::${name} ALIAS cti_${name})
  set_target_properties(cti_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_options(cti_${name} PRIVATE ${CTI_WARNINGS})
  target_include_directories(cti_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cti>)
  target_link_libraries(cti_${name} PUBLIC ${A_PUBLIC} PRIVATE ${A_PRIVATE})
  if(A_INSTALL)
    set_property(GLOBAL APPEND PROPERTY CTI_INSTALL_TARGETS cti_${name})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
    foreach(h IN LISTS A_INTERNAL_HEADERS)
      list(REMOVE_ITEM headers ${CMAKE_CURRENT_SOURCE_DIR}/${h})
    endforeach()
    install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cti/${rel})
  endif()
endfunction()

# Layers, lowest first: each may use only those above it in this list.
add_subdirectory(solvers)
add_subdirectory(core)
add_subdirectory(formulations)
add_subdirectory(experiments)

if(CTI_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- the installed package: find_package(cti) gives cti::core, cti::formulations, ...
get_property(cti_install_targets GLOBAL PROPERTY CTI_INSTALL_TARGETS)
install(TARGETS ${cti_install_targets} EXPORT ctiTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ctiTargets NAMESPACE cti:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cti)
set(cti_config_in "${PROJECT_BINARY_DIR}/ctiConfig.cmake.in")
file(WRITE ${cti_config_in} [=[
@PACKAGE_INIT@
# What the public cti headers include; everything else stays inside the libraries.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
if(NOT @CTI_SHARED_LIBS@)
  find_dependency(Boost 1.74)
  set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
  find_dependency(CGAL)
  find_dependency(Ceres)
  find_dependency(NLopt)
  find_dependency(PkgConfig)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
  find_dependency(yaml-cpp)
  find_dependency(fmt)
endif()
include("${CMAKE_CURRENT_LIST_DIR}/ctiTargets.cmake")
check_required_components(cti)
]=])
configure_package_config_file(${cti_config_in} ${PROJECT_BINARY_DIR}/ctiConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cti)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctiConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctiConfig.cmake ${PROJECT_BINARY_DIR}/ctiConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cti)
