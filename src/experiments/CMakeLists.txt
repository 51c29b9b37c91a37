rfidslam_add_module(experiments
  SOURCES sweep.cpp table.cpp registry.cpp tag_slam_pipeline.cpp kleiner.cpp
          kleiner_experiments.cpp tag_slam_outputs.cpp
          demo_steps.cpp paper_experiments.cpp datasets.cpp explore_outputs.cpp
          fingerprint_evaluation.cpp fingerprint_outputs.cpp vorst.cpp vorst_experiments.cpp
          tracking_experiments.cpp tracking_outputs.cpp
  PUBLIC_DEPS rfidslam::core rfidslam::world rfidslam::sim rfidslam::tracking rfidslam::tags rfidslam::mapping rfidslam::eval rfidslam::io rfidslam::viz
    rfidslam::fingerprints rfidslam::explore
  PRIVATE_DEPS TBB::tbb nlohmann_json::nlohmann_json)
