file(GLOB SMCTUNE_TUNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SMCTUNE_TUNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(smctune_tuner ${SMCTUNE_TUNER_SOURCES})
add_library(smctune::tuner ALIAS smctune_tuner)
target_link_libraries(smctune_tuner PUBLIC smctune::core smctune::objectives smctune::results
                                           ${SMCTUNE_NLOPT_TARGET} Ceres::ceres CLI11::CLI11
                                           Threads::Threads)

add_executable(smctune main.cpp)
target_link_libraries(smctune PRIVATE smctune::tuner)
