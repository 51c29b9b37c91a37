# A project outside rfidslam that finds the installed package and links two of its modules.
cmake_minimum_required(VERSION 3.25)
project(rfidslam_consumer LANGUAGES CXX)
find_package(rfidslam REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rfidslam::core rfidslam::graph)
