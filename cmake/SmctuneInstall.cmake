# Installation as a CMake package: `find_package(smctune CONFIG)` gives smctune::core,
# smctune::objectives, smctune::results and smctune::tuner (examples/consumer uses them).
#
# Headers install under <prefix>/include/smctune/<layer>/, so a consumer writes
# `#include <smctune/core/simulator.hpp>`. The headers include each other as "core/x.hpp", so the
# installed targets carry two include directories: <prefix>/include (for the smctune/ prefix) and
# <prefix>/include/smctune (for the headers' own includes). In the build tree the source root
# plays the second role (a FILE_SET with the source root as base directory).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SMCTUNE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/smctune)

# Declares the public headers of a layer library (every *.hpp of its folder), names its exported
# target smctune::<export_name>, and adds it to the install set.
function(smctune_export_library target export_name)
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES ${headers})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT smctuneTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/smctune
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${CMAKE_INSTALL_INCLUDEDIR}/smctune)
endfunction()

# The export set, the config and version files, and the executable.
function(smctune_install_package)
  # In a shared build the installed executable finds the installed libraries beside it.
  set_target_properties(smctune PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS smctune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT smctuneTargets NAMESPACE smctune:: DESTINATION ${SMCTUNE_INSTALL_CMAKEDIR})
  # NLopt and Ceres are PRIVATE to smctune::tuner; a static libsmctune_tuner.a still needs them
  # at the consumer's link step (CMake exports them as $<LINK_ONLY:...>), so the config file
  # looks them up then. A shared build (-DBUILD_SHARED_LIBS=ON) hides them completely.
  if(BUILD_SHARED_LIBS)
    set(SMCTUNE_STATIC_LIBS OFF)
  else()
    set(SMCTUNE_STATIC_LIBS ON)
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/smctuneConfig.cmake.in
    ${PROJECT_BINARY_DIR}/smctuneConfig.cmake INSTALL_DESTINATION ${SMCTUNE_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/smctuneConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/smctuneConfig.cmake
                ${PROJECT_BINARY_DIR}/smctuneConfigVersion.cmake
          DESTINATION ${SMCTUNE_INSTALL_CMAKEDIR})
endfunction()
