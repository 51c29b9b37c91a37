# The pipeline needs only core and graph (DESIGN's module order); its evaluation against truth
# and the paper's experiments live in experiments (fingerprint_evaluation.cpp, vorst.cpp).
rfidslam_add_module(fingerprints
  SOURCES config.cpp fingerprint.cpp features.cpp training.cpp knn.cpp covariance_table.cpp
          loop_closure.cpp pipeline.cpp reduced_graph.cpp synthetic.cpp online.cpp tag_mapping.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::graph
  PRIVATE_DEPS nanoflann::nanoflann TBB::tbb)
