# rfidslam_add_module(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One library target per module: rfidslam_<name>, alias rfidslam::<name>, exported for install.
# With RFIDSLAM_TOLERATE_MISSING_SOURCES (a developer option for shared work trees where a
# colleague's file is still being written), listed sources that do not exist are skipped.
option(RFIDSLAM_TOLERATE_MISSING_SOURCES "Skip listed source files that do not exist" OFF)
function(rfidslam_existing_sources out)
  set(kept)
  foreach(source IN LISTS ARGN)
    if(NOT RFIDSLAM_TOLERATE_MISSING_SOURCES OR EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
      list(APPEND kept ${source})
    endif()
  endforeach()
  set(${out} ${kept} PARENT_SCOPE)
endfunction()

function(rfidslam_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  rfidslam_existing_sources(ARG_SOURCES ${ARG_SOURCES})
  add_library(rfidslam_${name} ${ARG_SOURCES})
  add_library(rfidslam::${name} ALIAS rfidslam_${name})
  set_target_properties(rfidslam_${name} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(rfidslam_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(rfidslam_${name} PUBLIC cxx_std_20)
  target_link_libraries(rfidslam_${name} PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:rfidslam::warnings>)
  set_property(GLOBAL APPEND PROPERTY RFIDSLAM_EXPORTED_TARGETS rfidslam_${name})
endfunction()

# rfidslam_add_test(NAME SOURCES ... DEPS ...): one GoogleTest executable per module.
function(rfidslam_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  rfidslam_existing_sources(ARG_SOURCES ${ARG_SOURCES})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} rfidslam_test_support GTest::gtest_main
    GTest::gmock rapidcheck rapidcheck_gtest rfidslam::warnings)
  target_compile_definitions(${name} PRIVATE
    RFIDSLAM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    RFIDSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name}
    ENVIRONMENT "RC_PARAMS=seed=20061009 max_success=200")
endfunction()
