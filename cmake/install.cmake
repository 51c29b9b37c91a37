# Installs the libraries, headers and a CMake package so that find_package(rfidslam) works.
include(CMakePackageConfigHelpers)
get_property(exported GLOBAL PROPERTY RFIDSLAM_EXPORTED_TARGETS)
install(TARGETS ${exported} EXPORT rfidslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/rfidslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rfidslamTargets NAMESPACE rfidslam::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfidslam)
configure_package_config_file(cmake/rfidslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rfidslamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfidslam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rfidslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rfidslamConfig.cmake
  ${PROJECT_BINARY_DIR}/rfidslamConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfidslam)
