# data/double_pendulum_c0/README.md's walkthrough, end to end: import two sets of real
# recordings (one segment per file), fit with the default --params base and validate on the
# held-back set, with its figure (--plot); then the same fit again without --overwrite must be refused before any work,
# leaving the first result untouched; a fit with --weighting cv, and a bad --weighting and cv on one recording refused.
# Inputs: PA (passivearm), DATA (source data/double_pendulum_c0), WORK (a scratch folder).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include(${CMAKE_CURRENT_LIST_DIR}/walkthrough_step.cmake)
step(${PA} import ${DATA}/trajectory_00.csv ${DATA}/trajectory_01.csv ${DATA}/trajectory_02.csv
     ${DATA}/trajectory_03.csv --map ${DATA}/map.yaml -o ${WORK}/train.h5)
if(NOT last_output MATCHES "4 segment")
  message(FATAL_ERROR "expected 4 segments, got: ${last_output}")
endif()
step(${PA} import ${DATA}/trajectory_04.csv ${DATA}/trajectory_05.csv ${DATA}/trajectory_06.csv
     --map ${DATA}/map.yaml -o ${WORK}/test.h5)
step(${PA} fit ${WORK}/train.h5 --model ${DATA}/lab_model.yaml --validate ${WORK}/test.h5
     -o ${WORK}/fit --plot)
foreach(f fit.h5 fit.yaml fit.png)
  if(NOT EXISTS ${WORK}/${f})
    message(FATAL_ERROR "expected ${WORK}/${f}")
  endif()
endforeach()
foreach(text "kept at the starting model's values: m1 m2 JM1" "status ok" "tau1" "tau2"
             "plot -> ")
  string(FIND "${last_output}" "${text}" at)
  if(at LESS 0)
    message(FATAL_ERROR "expected '${text}' in the fit's report")
  endif()
endforeach()
file(SHA256 ${WORK}/fit.h5 before)
execute_process(COMMAND ${PA} fit ${WORK}/train.h5 --model ${DATA}/lab_model.yaml -o ${WORK}/fit
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "fit.h5: expected a new file" OR NOT out STREQUAL "")
  message(FATAL_ERROR "expected exit 2 before any work for an existing output, got ${rc}: ${out}${err}")
endif()
file(SHA256 ${WORK}/fit.h5 after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "the refused fit changed the existing result")
endif()
# The model file reloads as a robot section.
step(${PA} fit ${WORK}/train.h5 --model ${WORK}/fit.yaml -o ${WORK}/refit)
# The row weighting chosen by leaving each training recording out (docs/identification.md).
step(${PA} fit ${WORK}/train.h5 --model ${DATA}/lab_model.yaml --validate ${WORK}/test.h5
     --weighting cv -o ${WORK}/cv)
string(FIND "${last_output}" "row weighting by cross-validation over 4 segments: unweighted" at)
if(at LESS 0)
  message(FATAL_ERROR "expected the cross-validated weighting in the report, got: ${last_output}")
endif()
execute_process(COMMAND ${PA} fit ${WORK}/train.h5 --model ${DATA}/lab_model.yaml
                --weighting some -o ${WORK}/bad_weighting
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--weighting: expected residual, none or cv, got 'some'"
   OR EXISTS ${WORK}/bad_weighting.h5)
  message(FATAL_ERROR "expected exit 2 naming --weighting, got ${rc}: ${out}${err}")
endif()
execute_process(COMMAND ${PA} import ${DATA}/trajectory_04.csv --map ${DATA}/map.yaml
                -o ${WORK}/one.h5 RESULT_VARIABLE rc OUTPUT_QUIET)
execute_process(COMMAND ${PA} fit ${WORK}/one.h5 --model ${DATA}/lab_model.yaml --weighting cv
                -o ${WORK}/one_cv RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--weighting: expected cv with at least 2 recordings"
   OR EXISTS ${WORK}/one_cv.h5)
  message(FATAL_ERROR "expected exit 2 for cv on one recording, got ${rc}: ${out}${err}")
endif()
