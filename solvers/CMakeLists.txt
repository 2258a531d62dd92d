# cti_solvers: the only code that includes Ipopt, NLopt or Ceres headers. It depends on no
# other project library; callers describe problems with plain vectors and callbacks.
add_library(cti_solvers
  solver_report.cpp
  scalar_minimizer.cpp
  ipopt_solver.cpp
  least_squares.cpp
)
add_library(cti::solvers ALIAS cti_solvers)
target_include_directories(cti_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cti_solvers
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT NLopt::nlopt Ceres::ceres fmt::fmt)
