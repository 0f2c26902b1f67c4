# Every tests/test_*.cpp file joins one GoogleTest executable; each TEST is registered with CTest.
include(GoogleTest)
file(GLOB SMCTUNE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(smctune_tests ${SMCTUNE_TEST_SOURCES})
target_link_libraries(smctune_tests PRIVATE smctune::core smctune::objectives smctune::results
                                            GTest::gtest GTest::gmock GTest::gtest_main)
# tests/test_plant_expression.cpp compares the compiled programs with muParser's own evaluation.
target_link_libraries(smctune_tests PRIVATE muparser::muparser)
# dlopen: tests/test_results_c_export.cpp loads the exported C controller into a test harness.
target_link_libraries(smctune_tests PRIVATE ${CMAKE_DL_LIBS})
# Tests that read committed files (docs/parameters.md, results/gains/, examples/plants/) find them
# through this definition.
target_compile_definitions(smctune_tests PRIVATE SMCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET smctune_tuner)
  target_link_libraries(smctune_tests PRIVATE smctune::tuner smctune::cli)
  # The back-end tests drive NLopt and Ceres directly (the tuner links them PRIVATE).
  target_link_libraries(smctune_tests PRIVATE ${SMCTUNE_NLOPT_TARGET} Ceres::ceres)
  # The study store tests damage a store through SQL (tests/test_tuner_study_store.cpp).
  find_package(SQLite3 REQUIRED)
  target_link_libraries(smctune_tests PRIVATE SQLite::SQLite3)
endif()
if(TARGET smctune)
  # Tests that run the CLI find the executable through this definition.
  target_compile_definitions(smctune_tests PRIVATE SMCTUNE_EXE="$<TARGET_FILE:smctune>")
  add_dependencies(smctune_tests smctune)
endif()
gtest_discover_tests(smctune_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(SMCTUNE_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  file(GLOB SMCTUNE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  add_executable(smctune_bench ${SMCTUNE_BENCH_SOURCES})
  target_link_libraries(smctune_bench PRIVATE smctune::core smctune::objectives smctune::results
                                              benchmark::benchmark)
  target_compile_definitions(smctune_bench PRIVATE SMCTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET smctune_tuner)
    target_link_libraries(smctune_bench PRIVATE smctune::tuner smctune::cli)
  endif()
endif()

# The lane kernels share no code with the baseline build (tests/check_lane_kernel_symbols.sh).
find_program(SMCTUNE_NM nm)
if(SMCTUNE_NM AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME LaneKernelObjectsShareNoCode
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_lane_kernel_symbols.sh ${SMCTUNE_NM}
            "$<TARGET_OBJECTS:smctune_core>"
    COMMAND_EXPAND_LISTS)
endif()

# Install into a temporary prefix, build examples/consumer against it, check Table 3's ISE.
add_test(NAME PackageConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-consumer
          -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(PackageConsumer PROPERTIES TIMEOUT 300)

# MPI scale-out (cli/mpi.hpp): mpirun -np 1/2/3 gives the outputs of the run without mpirun.
if(SMCTUNE_HAVE_MPI AND TARGET smctune)
  add_test(NAME MpiOutputsMatchSerial
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:smctune> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/mpi-test
            -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.cmake)
  set_tests_properties(MpiOutputsMatchSerial PROPERTIES TIMEOUT 600)
endif()

# `smctune export` of every committed gain set: host (gcc, clang) and Cortex-M4F builds, replay
# to 1e-12, sizes and stack depth, and the emulated Cortex-M4 where qemu-system-arm is found.
if(TARGET smctune)
  add_test(NAME ExportCommittedGainSets
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_test.sh $<TARGET_FILE:smctune>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/export-test)
  set_tests_properties(ExportCommittedGainSets PROPERTIES TIMEOUT 600)
endif()
