# CTest "PackageConsumer": installs the build tree into a fresh prefix, builds examples/consumer
# against it with find_package(smctune CONFIG) and checks that the example's RBFDOSPNFTSM run on
# paper-4.1 reproduces Table 3's ISE 1.5375e-4 within 2% (the regenerated value is 0.04% off;
# 2% leaves room only for a broken build, not for a different controller).
# Run as: cmake -DBUILD_DIR=.. -DSOURCE_DIR=.. -DWORK_DIR=.. -DCXX=.. [-DLAUNCHER=..]
#               [-DBUILD_TYPE=..] -P consumer_test.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
set(cbuild ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run(install ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(configure_args -S ${SOURCE_DIR}/examples/consumer -B ${cbuild}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX})
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(configure ${CMAKE_COMMAND} ${configure_args})
# The package must come from the prefix just installed, not from the build tree.
file(STRINGS ${cbuild}/CMakeCache.txt dir_line REGEX "^smctune_DIR:")
if(NOT dir_line STREQUAL "smctune_DIR:PATH=${prefix}/lib/cmake/smctune")
  message(FATAL_ERROR "consumer found smctune elsewhere: ${dir_line}")
endif()
run(build ${CMAKE_COMMAND} --build ${cbuild})
run(example ${cbuild}/smctune_consumer)
message(STATUS "example printed: ${run_output}")

if(NOT run_output MATCHES "^ise=([-+0-9.eE]+) iae=([-+0-9.eE]+)\n$")
  message(FATAL_ERROR "unexpected output: '${run_output}'")
endif()
set(ise ${CMAKE_MATCH_1})
set(paper_ise 1.5375e-4)
# CMake's math() is integer-only and if(LESS) compares doubles: check |ise/paper - 1| < 0.02 as
# 0.98 paper < ise < 1.02 paper, bounds written out.
set(lo 1.50675e-4)
set(hi 1.56825e-4)
if(NOT (ise GREATER lo AND ise LESS hi))
  message(FATAL_ERROR "ISE ${ise} is not within 2% of Table 3's ${paper_ise} (${lo}..${hi})")
endif()
message(STATUS "ISE ${ise} within 2% of Table 3's ${paper_ise}")
