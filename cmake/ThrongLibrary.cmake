# throng_add_library(NAME SOURCES...): the library throng::NAME with public
# headers in libs/NAME/include/throng/NAME/, installed and exported.
function(throng_add_library name)
  add_library(throng_${name} ${ARGN})
  add_library(throng::${name} ALIAS throng_${name})
  set_target_properties(throng_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME throng_${name}
                                                  POSITION_INDEPENDENT_CODE ON)
  target_include_directories(throng_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(throng_${name} PUBLIC cxx_std_20)
  throng_set_warnings(throng_${name})
  install(TARGETS throng_${name} EXPORT ThrongTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
