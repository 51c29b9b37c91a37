cmake_minimum_required(VERSION 3.25)
project(rfidslam VERSION 0.1.0 LANGUAGES CXX)

# Modules in dependency order (DESIGN.md). Each module that exists adds its library from
# src/<module>/CMakeLists.txt and its tests from tests/<module>/CMakeLists.txt.
set(RFIDSLAM_MODULES core world sim tracking graph tags fingerprints mapping explore eval io viz
    experiments)

option(RFIDSLAM_BUILD_TESTS "Build the unit tests" ON)
option(RFIDSLAM_BUILD_BENCH "Build the micro benchmarks" OFF)
option(RFIDSLAM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(RFIDSLAM_WERROR "Treat warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)
include(cmake/module.cmake)

foreach(module IN LISTS RFIDSLAM_MODULES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

add_subdirectory(apps/rfidslam)

if(RFIDSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RFIDSLAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RFIDSLAM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)
