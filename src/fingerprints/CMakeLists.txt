# The pipeline needs only core and graph. evaluation.cpp and experiment.cpp (errors against
# truth, the paper's tables on simulated tours) also use sim, world and eval, privately.
rfidslam_add_module(fingerprints
  SOURCES config.cpp fingerprint.cpp features.cpp training.cpp knn.cpp covariance_table.cpp
          loop_closure.cpp pipeline.cpp synthetic.cpp online.cpp tag_mapping.cpp
          evaluation.cpp experiment.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph
  PRIVATE_DEPS rfidslam::sim rfidslam::world rfidslam::eval nanoflann::nanoflann TBB::tbb)
