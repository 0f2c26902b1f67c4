# The smctune command line: a library (so the tests can drive subcommands without a process) and
# the executable. CLI11 is linked here only. The library is internal (not installed), so it is
# static even in a shared build (-DBUILD_SHARED_LIBS=ON).
file(GLOB SMCTUNE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SMCTUNE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(smctune_cli STATIC ${SMCTUNE_CLI_SOURCES})
add_library(smctune::cli ALIAS smctune_cli)
target_link_libraries(smctune_cli PUBLIC smctune::tuner PRIVATE CLI11::CLI11)
if(SMCTUNE_HAVE_MPI)
  target_link_libraries(smctune_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(smctune_cli PRIVATE SMCTUNE_HAVE_MPI=1)
else()
  target_compile_definitions(smctune_cli PRIVATE SMCTUNE_HAVE_MPI=0)
endif()

add_executable(smctune main.cpp)
target_link_libraries(smctune PRIVATE smctune::cli)
