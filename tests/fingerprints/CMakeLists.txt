rfidslam_add_test(fingerprints_tests
  SOURCES fingerprint_test.cpp features_test.cpp training_test.cpp knn_test.cpp
          covariance_table_test.cpp loop_closure_test.cpp pipeline_test.cpp reduced_graph_test.cpp
          tag_mapping_test.cpp
  DEPS rfidslam::fingerprints rfidslam::eval)
