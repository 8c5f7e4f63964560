# Install the exported targets and a package config, so that another project
# can write find_package(Throng) and link throng::crowd (or any other library).
include(CMakePackageConfigHelpers)
set(THRONG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Throng)
install(EXPORT ThrongTargets NAMESPACE throng:: DESTINATION ${THRONG_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ThrongConfig.cmake.in
  ${CMAKE_BINARY_DIR}/ThrongConfig.cmake INSTALL_DESTINATION ${THRONG_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ThrongConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ThrongConfig.cmake ${CMAKE_BINARY_DIR}/ThrongConfigVersion.cmake
        ${CMAKE_CURRENT_LIST_DIR}/FindOSMesa.cmake DESTINATION ${THRONG_CMAKE_DIR})
