# The Python module: the extension _cti (pybind11, on the public API and the commands
# library) inside the package cti (the .py files of cti/). The build tree holds the package
# in build/experiments/python/cti, so that
#   PYTHONPATH=build/experiments/python /usr/bin/python3 -c 'import cti'
# works after `bash scripts/build.sh`; `cmake --install` puts it in
# <prefix>/${CTI_PYTHON_INSTALL_DIR}/cti, next to nothing else it needs but the cti libraries.
pybind11_add_module(cti_python MODULE NO_EXTRAS
  module.cpp errors.cpp interrupt_scope.cpp scenario.cpp formulations.cpp plan.cpp simulation.cpp experiment.cpp)
set_target_properties(cti_python PROPERTIES OUTPUT_NAME _cti LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cti)
target_compile_options(cti_python PRIVATE ${CTI_WARNINGS})
target_link_libraries(cti_python PRIVATE cti::commands cti::formulations cti::core nlohmann_json::nlohmann_json TBB::tbb)

# The pure-Python part of the package, its subpackages (cti/figures) and data (the palette) too, with the compiled
# module's type stubs (_cti.pyi, py.typed), copied next to the
# extension (configure_file re-runs when a file changes).
file(GLOB_RECURSE cti_python_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/cti/*.py ${CMAKE_CURRENT_SOURCE_DIR}/cti/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/cti/*.json
     ${CMAKE_CURRENT_SOURCE_DIR}/cti/py.typed)
foreach(src IN LISTS cti_python_sources)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/${src} ${CMAKE_CURRENT_BINARY_DIR}/${src} COPYONLY)
endforeach()

# Where the package is installed, relative to the prefix: lib/python3.11/site-packages by
# default (Debian's own layout would be lib/python3/dist-packages; set this to change it).
set(CTI_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Folder (relative to the install prefix) the Python package cti is installed into")
if(IS_ABSOLUTE "${CTI_PYTHON_INSTALL_DIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "CTI_PYTHON_INSTALL_DIR and CMAKE_INSTALL_LIBDIR must be relative to the prefix")
endif()
# The installed extension finds the cti libraries from where it lies.
file(RELATIVE_PATH cti_python_to_libs "/${CTI_PYTHON_INSTALL_DIR}/cti" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(cti_python PROPERTIES INSTALL_RPATH "$ORIGIN/${cti_python_to_libs}")
install(TARGETS cti_python LIBRARY DESTINATION ${CTI_PYTHON_INSTALL_DIR}/cti)
foreach(src IN LISTS cti_python_sources)
  get_filename_component(dir ${src} DIRECTORY)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${src} DESTINATION ${CTI_PYTHON_INSTALL_DIR}/${dir})
endforeach()
