# The README's data walkthrough, end to end: regenerate the example CSV from its session config
# and check it is the committed file byte for byte; import it; fit it with a held-back share;
# run Fig. 5a on the lab arm with the fitted model.
# Inputs: PA (passivearm), DATA (source data/lab_arm), WORK (a scratch folder).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include(${CMAKE_CURRENT_LIST_DIR}/walkthrough_step.cmake)
step(${PA} run ${DATA}/session.yaml -o ${WORK})
step(${PA} export ${WORK}/lab_session.h5 --map ${DATA}/map.yaml --digits 8 -o ${WORK}/session.csv)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/session.csv ${DATA}/session.csv
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "data/lab_arm/session.csv is not what session.yaml produces: regenerate it")
endif()
step(${PA} import ${DATA}/session.csv --map ${DATA}/map.yaml -o ${WORK}/session.h5)
step(${PA} fit ${WORK}/session.h5 --model ${DATA}/nominal.yaml --params m2,D1,JM --holdout 0.2
     -o ${WORK}/lab_fit)
# The documented true values: m2 = 1.2 kg, D1 = 2.6 N m s/rad, J_M = 0.25 kg m^2, within 1%.
foreach(pair "m2;1.2" "D1;2.6" "JM1;0.25")
  list(GET pair 0 name)
  list(GET pair 1 truth)
  string(REGEX MATCH "  ${name} += ([0-9.e+-]+)" m "${last_output}")
  set(v "${CMAKE_MATCH_1}")
  if(v STREQUAL "")
    message(FATAL_ERROR "no estimate of ${name} in:\n${last_output}")
  endif()
  execute_process(COMMAND /usr/bin/python3 -c "import sys; sys.exit(0 if abs(${v}/${truth}-1) < 0.01 else 1)"
                  RESULT_VARIABLE ok)
  if(NOT ok EQUAL 0)
    message(FATAL_ERROR "${name} = ${v}, expected ${truth} within 1%")
  endif()
endforeach()
if(NOT last_output MATCHES "validation on held-back data")
  message(FATAL_ERROR "no validation report")
endif()
file(READ ${DATA}/fig5a_lab.yaml config)
string(REPLACE "../../out/data/lab_fit.yaml" "${WORK}/lab_fit.yaml" config "${config}")
file(WRITE ${WORK}/fig5a_lab.yaml "${config}")
step(${PA} run ${WORK}/fig5a_lab.yaml -o ${WORK})
if(NOT last_output MATCHES "fig5a_lab_fitted: ok")
  message(FATAL_ERROR "the run with the fitted model did not finish ok")
endif()
