file(GLOB SMCTUNE_RESULTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(smctune_results ${SMCTUNE_RESULTS_SOURCES})
add_library(smctune::results ALIAS smctune_results)
smctune_export_library(smctune_results results)
target_link_libraries(smctune_results PUBLIC smctune::core smctune::objectives
                                              nlohmann_json::nlohmann_json)

# Version and commit for the provenance of every summary, refreshed at every build.
set(SMCTUNE_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/smctune_git_version.h)
add_custom_target(smctune_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SMCTUNE_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/git_version.cmake
  BYPRODUCTS ${SMCTUNE_VERSION_HEADER}
  COMMENT "smctune version header")
add_dependencies(smctune_results smctune_git_version)
target_include_directories(smctune_results PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# The report page's own script and style (results/html/), built into the library as text.
set(SMCTUNE_REPORT_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/html_assets_embedded.cpp)
set(SMCTUNE_REPORT_JS ${CMAKE_CURRENT_SOURCE_DIR}/html/report_core.js
                      ${CMAKE_CURRENT_SOURCE_DIR}/html/report_svg.js)
string(REPLACE ";" "," SMCTUNE_REPORT_JS_ARG "${SMCTUNE_REPORT_JS}")
add_custom_command(
  OUTPUT ${SMCTUNE_REPORT_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DJS=${SMCTUNE_REPORT_JS_ARG}
          -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/html/report.css -DOUT=${SMCTUNE_REPORT_ASSETS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/html/embed.cmake
  DEPENDS ${SMCTUNE_REPORT_JS} ${CMAKE_CURRENT_SOURCE_DIR}/html/report.css
          ${CMAKE_CURRENT_SOURCE_DIR}/html/embed.cmake
  COMMENT "smctune report script and style")
target_sources(smctune_results PRIVATE ${SMCTUNE_REPORT_ASSETS})
