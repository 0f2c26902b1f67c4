file(GLOB SMCTUNE_TUNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(smctune_tuner ${SMCTUNE_TUNER_SOURCES})
add_library(smctune::tuner ALIAS smctune_tuner)
smctune_export_library(smctune_tuner tuner)
target_link_libraries(smctune_tuner PUBLIC smctune::core smctune::objectives smctune::results
                                           Threads::Threads
                                    PRIVATE ${SMCTUNE_NLOPT_TARGET} Ceres::ceres)
find_package(SQLite3 REQUIRED)
target_link_libraries(smctune_tuner PRIVATE SQLite::SQLite3)
