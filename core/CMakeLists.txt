add_library(smctune_core
  plant.cpp disturbance.cpp reference.cpp surface.cpp reaching_law.cpp rbf.cpp observer.cpp
  differentiator.cpp integrator.cpp controller.cpp parameters.cpp parameters_doc.cpp scenario.cpp
  simulator.cpp sim_parts.cpp actuator.cpp sensor.cpp limits.cpp plant_expression.cpp
  expression_compile.cpp
  batch_simulator.cpp
  batch_setup.cpp
  lane_kernels.cpp)
add_library(smctune::core ALIAS smctune_core)
smctune_export_library(smctune_core core)
target_link_libraries(smctune_core PUBLIC Eigen3::Eigen PRIVATE muparser::muparser)

# Lane-batched simulation (batch_simulator.hpp): the kernel is compiled once per instruction set
# (SSE2 = the x86-64 baseline, AVX2 and AVX-512 F/CD/BW/DQ where the compiler takes the flags;
# AVX2 and AVX-512 also with two registers per value) and chosen at run time by CPU detection,
# so the build runs on any x86-64 machine whatever it was built on.
# -ffp-contract=off: no multiply-add fusion, so every lane computes the scalar simulator's
# roundings. xsimd is header-only and used privately by these files (include path only, so the
# exported package does not depend on it).
find_package(xsimd CONFIG REQUIRED)
get_target_property(SMCTUNE_XSIMD_INCLUDE xsimd INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(smctune_core PRIVATE ${SMCTUNE_XSIMD_INCLUDE})
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(smctune_core PRIVATE SMCTUNE_LANES_X86)
  target_sources(smctune_core PRIVATE batch_kernel_sse2.cpp)
  set_source_files_properties(batch_kernel_sse2.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
  check_cxx_compiler_flag(-mavx2 SMCTUNE_HAVE_MAVX2)
  if(SMCTUNE_HAVE_MAVX2)
    target_compile_definitions(smctune_core PRIVATE SMCTUNE_LANES_AVX2)
    target_sources(smctune_core PRIVATE batch_kernel_avx2.cpp batch_kernel_avx2x2.cpp)
    set_source_files_properties(batch_kernel_avx2.cpp batch_kernel_avx2x2.cpp PROPERTIES
                                COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  endif()
  # GCC 12 reports false "(may be) used uninitialized" warnings inside xsimd's AVX-512 code (intrinsics
  # header); silenced for that file only.
  # AVX-512 F, CD, BW and DQ (every AVX-512 CPU since Skylake-SP): without DQ, xsimd converts
  # int64 to double lane by lane and its log took 2.4x as long (measured on 8-lane batches);
  # xsimd's DQ architecture builds on CD, whose register alias xsimd declares only with BW.
  check_cxx_compiler_flag("-mavx512f -mavx512cd -mavx512bw -mavx512dq" SMCTUNE_HAVE_MAVX512)
  if(SMCTUNE_HAVE_MAVX512)
    target_compile_definitions(smctune_core PRIVATE SMCTUNE_LANES_AVX512)
    target_sources(smctune_core PRIVATE batch_kernel_avx512.cpp batch_kernel_avx512x2.cpp)
    set_source_files_properties(batch_kernel_avx512.cpp batch_kernel_avx512x2.cpp PROPERTIES COMPILE_OPTIONS
      "-mavx512f;-mavx512cd;-mavx512bw;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized;-Wno-uninitialized")
  endif()
else()
  # Other processors: one kernel for xsimd's default architecture of the compiler's flags.
  target_sources(smctune_core PRIVATE batch_kernel_portable.cpp)
  set_source_files_properties(batch_kernel_portable.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
  target_compile_definitions(smctune_core PRIVATE SMCTUNE_LANES_PORTABLE_WIDTH=2)
endif()

# The expression plant's program (core/law_expression.hpp) is instantiated for double here and
# for the lane vectors in the kernels: no multiply-add fusion here either, at any -march.
set_source_files_properties(plant_expression.cpp expression_compile.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off")
