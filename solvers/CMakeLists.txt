# cti::solvers: the only code that includes Ipopt, NLopt or Ceres headers. It depends on no
# other project library; callers describe problems with plain vectors and callbacks.
cti_add_library(solvers INSTALL
  SOURCES solver_report.cpp scalar_minimizer.cpp ipopt_solver.cpp least_squares.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT NLopt::nlopt Ceres::ceres fmt::fmt)
