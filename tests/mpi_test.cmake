# CTest driver (only when MPI is found): `mpirun -np N smctune tune|validate ...` (also with
# --lanes on) writes the same outputs as the run without mpirun, outside gains.json's provenance block (which records the
# rank count) and history.csv's wall-time column.
#   cmake -DEXE=smctune -DMPIEXEC=mpiexec -DSOURCE_DIR=... -DWORK_DIR=... -P mpi_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
# The CI runs as root; OpenMPI refuses that without both the flag and these variables.
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(MPIRUN ${MPIEXEC} --oversubscribe --allow-run-as-root)
file(WRITE ${WORK_DIR}/s41.json "{\"name\": \"short-4.1\", \"duration\": 1.0}")
file(WRITE ${WORK_DIR}/s42.json
     "{\"name\": \"short-4.2\", \"duration\": 1.0, \"reference\": {\"type\": \"paper-eq58\"}}")
set(ENSEMBLE ${SOURCE_DIR}/examples/ensembles/pendulum-robust.json)

function(run name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

function(gains_without_provenance file var)
  file(READ ${file} json)
  string(JSON json REMOVE "${json}" tuning provenance)
  set(${var} "${json}" PARENT_SCOPE)
endfunction()

function(history_without_wall_time file var)
  file(READ ${file} text)
  string(REGEX REPLACE ",[^,\n]*\n" "\n" text "${text}")
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

# tune: a pagmo generation and the BOBYQA points, two scenarios per evaluation.
set(TUNE tune --scenario ${WORK_DIR}/s41.json --scenario ${WORK_DIR}/s42.json
    --free alpha1,k3,k4,k --algorithm pagmo:cmaes,LN_BOBYQA --budget 40 --seed 3 --starts 2
    --threads 2 --batch-threads 1)
run(serial ${EXE} ${TUNE} --out ${WORK_DIR}/tune-serial)
run(np1 ${MPIRUN} -np 1 ${EXE} ${TUNE} --out ${WORK_DIR}/tune-np1)
run(np2 ${MPIRUN} -np 2 ${EXE} ${TUNE} --out ${WORK_DIR}/tune-np2)
run(np2-lanes ${MPIRUN} -np 2 ${EXE} ${TUNE} --lanes on --out ${WORK_DIR}/tune-np2-lanes)
gains_without_provenance(${WORK_DIR}/tune-serial/gains.json ref)
history_without_wall_time(${WORK_DIR}/tune-serial/history.csv href)
foreach(np 1 2 2-lanes)
  gains_without_provenance(${WORK_DIR}/tune-np${np}/gains.json got)
  if(NOT got STREQUAL ref)
    message(FATAL_ERROR "gains.json of mpirun -np ${np} differs from the run without mpirun")
  endif()
  history_without_wall_time(${WORK_DIR}/tune-np${np}/history.csv hgot)
  if(NOT hgot STREQUAL href)
    message(FATAL_ERROR "history.csv of mpirun -np ${np} differs from the run without mpirun")
  endif()
  file(READ ${WORK_DIR}/tune-np${np}/gains.json json)
  string(JSON ranks GET "${json}" tuning provenance mpi_ranks)
  string(REGEX REPLACE "-lanes$" "" np "${np}")
  if(NOT ranks EQUAL np)
    message(FATAL_ERROR "provenance.mpi_ranks = ${ranks}, expected ${np}")
  endif()
endforeach()

# A study killed under mpirun resumes under mpirun to the same result: every rank opens the
# store at once to read the study's command (the store's busy timeout makes them wait for each
# other's lock instead of failing with "database is locked").
execute_process(COMMAND ${CMAKE_COMMAND} -E env SMCTUNE_TEST_INTERRUPT=KILL:20:flush
                        ${MPIRUN} -x SMCTUNE_TEST_INTERRUPT -np 2 ${EXE} ${TUNE}
                        --out ${WORK_DIR}/tune-killed
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0 OR NOT EXISTS ${WORK_DIR}/tune-killed.partial/study.db)
  message(FATAL_ERROR "the killed mpirun -np 2 tune (${rc}) left no study to resume")
endif()
run(resume-np2 ${MPIRUN} -np 2 ${EXE} tune --resume ${WORK_DIR}/tune-killed)
gains_without_provenance(${WORK_DIR}/tune-killed/gains.json got)
if(NOT got STREQUAL ref)
  message(FATAL_ERROR "gains.json of the resumed mpirun -np 2 tune differs from the run without "
                      "mpirun")
endif()

# validate: 5 held-out samples x 2 sets, spread unevenly over 2 and 3 ranks.
set(VALIDATE validate --gains ${SOURCE_DIR}/results/gains/rbfdospnftsm-paper-4.1.json
    --ensemble ${ENSEMBLE} --first 1000 --samples 5 --threads 1)
run(vserial ${EXE} ${VALIDATE} --out ${WORK_DIR}/val-serial)
run(vnp2-lanes ${MPIRUN} -np 2 ${EXE} ${VALIDATE} --lanes on --out ${WORK_DIR}/val-np2-lanes)
foreach(np 2 3 2-lanes)
  if(NOT np STREQUAL "2-lanes")
    run(vnp${np} ${MPIRUN} -np ${np} ${EXE} ${VALIDATE} --out ${WORK_DIR}/val-np${np})
  endif()
  foreach(f validation.json samples.csv report.md)
    file(READ ${WORK_DIR}/val-serial/${f} a)
    file(READ ${WORK_DIR}/val-np${np}/${f} b)
    if(NOT a STREQUAL b)
      message(FATAL_ERROR "validate ${f} of mpirun -np ${np} differs from the run without mpirun")
    endif()
  endforeach()
endforeach()

# validate of the expression-plant ensemble: the lanes under -np 2 against the serial scalar run.
set(XVALIDATE validate --gains ${SOURCE_DIR}/results/gains/rbfdospnftsm-robust.json
    --ensemble ${SOURCE_DIR}/examples/ensembles/pendulum-expression-robust.json --first 1000
    --samples 6 --threads 1)
run(xserial ${EXE} ${XVALIDATE} --lanes off --out ${WORK_DIR}/xval-serial)
run(xnp2-lanes ${MPIRUN} -np 2 ${EXE} ${XVALIDATE} --lanes on --out ${WORK_DIR}/xval-np2-lanes)
foreach(f validation.json samples.csv report.md)
  file(READ ${WORK_DIR}/xval-serial/${f} a)
  file(READ ${WORK_DIR}/xval-np2-lanes/${f} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "validate ${f} of the expression ensemble differs under mpirun -np 2 --lanes on")
  endif()
endforeach()

# Bad input under mpirun: exit code 2 from every rank, nothing created.
execute_process(COMMAND ${MPIRUN} -np 2 ${EXE} ${TUNE} --budget 0 --out ${WORK_DIR}/bad
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR EXISTS ${WORK_DIR}/bad OR EXISTS ${WORK_DIR}/bad.partial)
  message(FATAL_ERROR "bad input under mpirun: rc ${rc}, or output was created\n${err}")
endif()
message(STATUS "mpirun outputs match the runs without mpirun")
