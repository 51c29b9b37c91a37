rfidslam_add_module(graph
  SOURCES pose_graph.cpp edge_errors.cpp graph_check.cpp robust_kernel.cpp
          block_cholesky.cpp normal_equations.cpp optimizer.cpp linear_solve.cpp initialization.cpp
          marginals.cpp ceres_backend.cpp
          synthetic.cpp
  PUBLIC_DEPS rfidslam::core Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres SuiteSparse::cholmod)
