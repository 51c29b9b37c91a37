rfidslam_add_module(fingerprints
  SOURCES config.cpp fingerprint.cpp features.cpp training.cpp knn.cpp covariance_table.cpp
          loop_closure.cpp pipeline.cpp synthetic.cpp online.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph
  PRIVATE_DEPS nanoflann::nanoflann TBB::tbb)
