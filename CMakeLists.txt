cmake_minimum_required(VERSION 3.25)
project(smctune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMCTUNE_BUILD_TESTS "Build the unit tests" ON)
option(SMCTUNE_BUILD_BENCHMARKS "Build the Google Benchmark executable" ON)
option(SMCTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SMCTUNE_FUZZ "Build the libFuzzer targets (clang; tests/fuzz)" OFF)
if(SMCTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SMCTUNE_FUZZ)
  # Every library is instrumented for coverage and sanitized; the fuzz targets add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# -fno-math-errno lets the compiler inline sqrt and fuse sin/cos without changing IEEE results;
# -ffast-math is deliberately NOT used: the simulator relies on std::isfinite.
add_compile_options(-Wall -Wextra -Wpedantic -fno-math-errno)

find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(NLopt CONFIG REQUIRED)
find_package(Ceres CONFIG REQUIRED)
find_package(muparser CONFIG REQUIRED)  # expression plants (core/plant_expression.hpp)
find_package(Threads REQUIRED)
find_package(Pagmo CONFIG REQUIRED)
# MPI scale-out (cli/mpi.hpp): built when MPI is found, unless -DSMCTUNE_WITH_MPI=OFF.
option(SMCTUNE_WITH_MPI "Build the MPI evaluator of tune and validate when MPI is found" ON)
set(SMCTUNE_HAVE_MPI OFF)
if(SMCTUNE_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SMCTUNE_HAVE_MPI ON)
  endif()
endif()
message(STATUS "smctune: MPI scale-out ${SMCTUNE_HAVE_MPI}")
if(TARGET NLopt::nlopt_cxx)
  set(SMCTUNE_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(SMCTUNE_NLOPT_TARGET NLopt::nlopt)
endif()

include(cmake/SmctuneInstall.cmake)  # smctune_export_library() and the package files

add_subdirectory(core)
add_subdirectory(objectives)
add_subdirectory(results)
add_subdirectory(tuner)
add_subdirectory(cli)
smctune_install_package()

if(SMCTUNE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SMCTUNE_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
