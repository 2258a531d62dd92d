# Checks that dependencies point one way: a source file may include project headers only from
# its own folder's layer or a lower one. Layers, lowest first (the order of the targets in
# the CMake files). Run as: cmake -DSOURCE_DIR=<cti> -P tests/check_layers.cmake
set(layers
  solvers
  core/model core/threats core/graph core/trajectory core/coordination core/network core/planning
  core/simulation
  formulations
  experiments/records experiments/figures experiments/replay experiments/runner experiments/cluster
  experiments/report experiments/commands
  experiments/cli experiments/python experiments/benchmarks
  tests)

function(layer_of path out)
  set(best -1)
  set(i 0)
  foreach(l IN LISTS layers)
    string(LENGTH "${l}/" n)
    string(SUBSTRING "${path}" 0 ${n} head)
    if(head STREQUAL "${l}/")
      set(best ${i})
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
  set(${out} ${best} PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/solvers/*.[ch]pp ${SOURCE_DIR}/core/*.[ch]pp ${SOURCE_DIR}/formulations/*.[ch]pp
  ${SOURCE_DIR}/experiments/*.[ch]pp)
set(violations 0)
foreach(src IN LISTS sources)
  layer_of("${src}" own)
  if(own LESS 0)
    message(SEND_ERROR "${src}: not in any layer (add its folder to tests/check_layers.cmake)")
    math(EXPR violations "${violations} + 1")
    continue()
  endif()
  file(STRINGS ${SOURCE_DIR}/${src} includes REGEX "^#include \"[^\"]+\"")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" header "${line}")
    layer_of("${header}" dep)
    if(dep GREATER own)
      list(GET layers ${own} own_name)
      list(GET layers ${dep} dep_name)
      message(SEND_ERROR "${src} (${own_name}) includes ${header} (${dep_name}): a lower layer must not include a higher one")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
endforeach()
list(LENGTH sources count)
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} layering violation(s) in ${count} files")
endif()
message(STATUS "layers: ${count} files, every include points down")
