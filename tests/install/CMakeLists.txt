# find_package(rfidslam) from a consumer project, against an installed copy of this build.
# Not under sanitizers: the consumer is built without them and cannot link instrumented code.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize")
  return()
endif()
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 600)
