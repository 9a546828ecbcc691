# The same sweep serially (-j 1) and under mpirun with 2 ranks: the summaries (without wall
# times) and every run file must be identical. Inputs: PA, MPIRUN, SWEEP, WORK.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND ${PA} sweep ${SWEEP} -j 1 -o ${WORK}/serial RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "serial sweep failed (${rc}):\n${out}\n${err}")
endif()
# OpenMPI refuses root unless told; --oversubscribe allows 2 ranks on any core count; in
# containers the shared-memory transport's single-copy mechanism (CMA) is often not permitted.
set(ENV{OMPI_MCA_btl_vader_single_copy_mechanism} none)
execute_process(COMMAND ${MPIRUN} --allow-run-as-root --oversubscribe -np 2
                        ${PA} sweep ${SWEEP} -o ${WORK}/mpi
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "MPI sweep failed (${rc}):\n${out}\n${err}")
endif()
message(STATUS "${out}")
function(strip_times file result)
  file(STRINGS ${file} lines)
  set(kept "")
  foreach(line IN LISTS lines)
    string(REPLACE "," ";" cells "${line}")
    list(REMOVE_AT cells 5 6)  # skipped, wall_seconds
    list(APPEND kept "${cells}")
  endforeach()
  set(${result} "${kept}" PARENT_SCOPE)
endfunction()
strip_times(${WORK}/serial/summary.csv a)
strip_times(${WORK}/mpi/summary.csv b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the MPI summary differs from the serial one")
endif()
file(GLOB runs RELATIVE ${WORK}/serial ${WORK}/serial/mpi_small_*.h5)
list(LENGTH runs count)
if(NOT count EQUAL 8)
  message(FATAL_ERROR "expected 8 run files, got ${count}")
endif()
foreach(r IN LISTS runs)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/serial/${r} ${WORK}/mpi/${r}
                  RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "${r} differs between the serial and the MPI sweep")
  endif()
endforeach()
message(STATUS "MPI sweep (2 ranks) = serial sweep: ${count} runs, identical files")
