# FindOSMesa: Mesa's off-screen rendering library, through pkg-config.
# Defines OSMesa_FOUND and the imported target OSMesa::OSMesa.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
include(FindPackageHandleStandardArgs)
find_library(OSMesa_LIBRARY NAMES OSMesa HINTS ${PC_OSMESA_LIBRARY_DIRS})
find_path(OSMesa_INCLUDE_DIR GL/osmesa.h HINTS ${PC_OSMESA_INCLUDE_DIRS})
find_package_handle_standard_args(OSMesa REQUIRED_VARS OSMesa_LIBRARY OSMesa_INCLUDE_DIR PC_OSMESA_FOUND
                                  VERSION_VAR PC_OSMESA_VERSION)
if(OSMesa_FOUND AND NOT TARGET OSMesa::OSMesa)
  add_library(OSMesa::OSMesa INTERFACE IMPORTED)
  target_link_libraries(OSMesa::OSMesa INTERFACE PkgConfig::PC_OSMESA)
endif()
