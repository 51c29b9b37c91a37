rfidslam_add_module(core
  SOURCES pose2.cpp gaussian.cpp random.cpp errors.cpp version.cpp trajectory.cpp
  PUBLIC_DEPS Eigen3::Eigen)
