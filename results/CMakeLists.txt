file(GLOB SMCTUNE_RESULTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(smctune_results ${SMCTUNE_RESULTS_SOURCES})
add_library(smctune::results ALIAS smctune_results)
target_link_libraries(smctune_results PUBLIC smctune::core smctune::objectives nlohmann_json::nlohmann_json)
target_compile_definitions(smctune_results PRIVATE SMCTUNE_VERSION="${PROJECT_VERSION}"
                                                   SMCTUNE_GIT_COMMIT="${SMCTUNE_GIT_COMMIT}")
