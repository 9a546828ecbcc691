# One test executable per module; the allocation counter replaces malloc, so it has its own.
function(passivearm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main ${PASSIVEARM_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

passivearm_test(core_model_tests
  SOURCES core/model/dynamics_test.cpp core/model/model_test.cpp core/model/fast_sincos_test.cpp
          core/model/error_test.cpp
          core/model/articulated_dynamics_test.cpp core/model/two_link_dynamics_test.cpp
          core/model/momentum_regressor_test.cpp core/model/operational_coordinates_test.cpp
          core/model/operational_coupling_test.cpp core/model/regressor_test.cpp
          core/model/recursive_operational_test.cpp core/model/singularity_measure_test.cpp
          core/model/small_lu_test.cpp core/model/types_test.cpp
  LIBS passivearm::model)
# The model, the law and the plant against Orocos KDL and MuJoCo (cmake/peer_libraries.cmake);
# a test whose peer was not found reports as skipped.
passivearm_test(core_peer_tests
  SOURCES core/model/peer_dynamics_test.cpp core/control/peer_law_test.cpp
          core/sim/peer_plant_test.cpp
  LIBS passivearm::sim)
foreach(peer passivearm_peer_kdl passivearm_peer_mujoco)
  if(TARGET ${peer})
    target_link_libraries(core_peer_tests PRIVATE ${peer})
  endif()
endforeach()
passivearm_test(core_control_tests
  SOURCES core/control/controllers_test.cpp core/control/excitation_test.cpp
          core/control/feedback_options_test.cpp core/control/singularity_guard_test.cpp
          core/control/singularity_map_test.cpp core/control/supervisor_test.cpp
          core/control/trajectory_test.cpp
  LIBS passivearm::control)
passivearm_test(core_sim_tests
  SOURCES core/sim/plant_test.cpp core/sim/sensors_test.cpp core/sim/ode_integrator_test.cpp
          core/sim/deviation_rhs_test.cpp core/sim/serial_vector_ops_test.cpp
          core/sim/dense_solver_ops_test.cpp core/sim/fixed_point_solver_ops_test.cpp
          core/sim/continued_restarts_test.cpp core/sim/digital_loop_test.cpp
          core/sim/recording_test.cpp
  LIBS passivearm::sim SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
       SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
# serial_vector_ops.hpp, dense_solver_ops.hpp, fixed_point_solver_ops.hpp and
# continued_restarts.hpp are private to sim.
target_include_directories(core_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/sim/src)
passivearm_test(experiments_tests
  SOURCES experiments/io/config_test.cpp experiments/run_test.cpp experiments/ptp_singularity_test.cpp
          experiments/io/csv_log_test.cpp experiments/sweep_test.cpp
          experiments/metrics_test.cpp experiments/adaptive_runs_test.cpp
          experiments/io/atomic_write_test.cpp experiments/io/h5_writer_test.cpp
          experiments/budget_test.cpp
  LIBS passivearm::experiments hdf5::hdf5_cpp hdf5::hdf5)
# h5_writer.hpp is private to experiments.
target_include_directories(experiments_tests PRIVATE ${PROJECT_SOURCE_DIR}/experiments/src/io)
target_compile_definitions(experiments_tests PRIVATE
  PASSIVEARM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/experiments"
  PASSIVEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
passivearm_test(identification_tests
  SOURCES identification/simulated_arm_test.cpp identification/residual_correlation_test.cpp
  LIBS passivearm::identification passivearm::sim)
# residual_correlation.hpp is private to identification.
target_include_directories(identification_tests PRIVATE ${PROJECT_SOURCE_DIR}/identification/src)
# Identification on logs the experiments layer makes (shipped configs) or imports (CSV).
passivearm_test(experiments_identification_tests
  SOURCES experiments/identification/equation_error_test.cpp
          experiments/identification/uneven_sampling_test.cpp
          experiments/identification/general_arm_test.cpp
          experiments/identification/real_arm_test.cpp
  LIBS passivearm::identification passivearm::experiments)
target_compile_definitions(experiments_identification_tests PRIVATE
  PASSIVEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
passivearm_test(core_no_allocation_tests
  SOURCES core/no_allocation_test.cpp support/alloc_counter.cpp
  LIBS passivearm::core passivearm::sim)

# cmake --install, then a separate project that find_package(passivearm COMPONENTS core)s,
# links core and runs the README's sample loop.
add_test(NAME install.consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
    -DREADME=${PROJECT_SOURCE_DIR}/README.md
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)

# The Python (h5py) reader, with Debian's python3.
add_test(NAME experiments.python_reader
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/python_reader_test.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs/fig5a_ideal.yaml
          ${PROJECT_SOURCE_DIR}/experiments/python ${CMAKE_CURRENT_BINARY_DIR}/python_reader_work)

# The summary of scripts/bench-against-commit.sh, on rounds whose medians are known.
add_test(NAME bench.against_commit_summary
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/against_commit_summary_test.py
          ${PROJECT_SOURCE_DIR}/bench)

# Every shipped config's result, dataset by dataset, against digests written by the code before
# the restructuring (issue: behaviour unchanged). Regenerate only for an intended change of numbers.
add_test(NAME experiments.result_digests
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/result_digests.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs
          ${CMAKE_CURRENT_BINARY_DIR}/result_digests_work
          ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fixtures/result_digests.json)

# Issue 18: the same sweep at -j 1, -j 2 and resumed gives the same run files.
add_test(NAME experiments.sweep_determinism
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweep_determinism.py
          $<TARGET_FILE:passivearm> ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_determinism_work)

# Issue 18: kill -9 at random moments never leaves a half-written result or a stale temporary.
add_test(NAME experiments.kill_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/kill_run.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs/excite_realistic.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/kill_run_work 30)

# Issue 18: the malformed-input corpus (configs, HDF5 logs, CSVs, sweeps): each case's exit
# code and message, no crash, no hang, nothing written on exit 2.
add_test(NAME experiments.malformed_corpus
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/corpus.py
          $<TARGET_FILE:passivearm> ${CMAKE_CURRENT_SOURCE_DIR}/experiments/corpus
          ${CMAKE_CURRENT_BINARY_DIR}/corpus_work)

# Issue 18: sweeps killed with SIGKILL at random moments resume to what an uninterrupted sweep
# gives; outputs on a read-only folder or a full disk fail cleanly.
add_test(NAME experiments.kill_sweep
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/kill_sweep.py
          $<TARGET_FILE:passivearm> ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/kill_sweep_work 30)
add_test(NAME experiments.output_faults
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/output_faults.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output_faults_work)

# Issue 14 (discoverable): `list` names every shipped config and sweep with its description;
# `run --dump-config` prints each config resolved, writes nothing, and round-trips.
add_test(NAME cli.list COMMAND $<TARGET_FILE:passivearm> list)
set_tests_properties(cli.list PROPERTIES PASS_REGULAR_EXPRESSION
                     "fig5a_ideal +Step response.*three_link_xy.*sweeps.*fig5a_payload")
add_test(NAME cli.run_dump_config
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/dump_config.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs
          ${CMAKE_CURRENT_SOURCE_DIR}/experiments/bad_configs/11_negative_pole.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/dump_config_work)

# No option default written twice: config.hpp takes the library's defaults by reference.
add_test(NAME experiments.defaults_written_once
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/defaults_once.py
          ${PROJECT_SOURCE_DIR})

# CLI smoke tests: every subcommand answers --help, runs, and maps errors to exit status 2.
set(PA $<TARGET_FILE:passivearm>)
set(CLI_WORK ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
foreach(sub run reproduce singularity fit import export sweep table list plot animate)
  add_test(NAME cli.help_${sub} COMMAND ${PA} ${sub} --help)
  set_tests_properties(cli.help_${sub} PROPERTIES PASS_REGULAR_EXPRESSION "Usage|OPTIONS")
endforeach()
add_test(NAME cli.version COMMAND ${PA} --version)
add_test(NAME cli.run COMMAND ${PA} run ${PROJECT_SOURCE_DIR}/experiments/configs/fig5b_ideal.yaml
                               -o ${CLI_WORK}/run --overwrite)
set_tests_properties(cli.run PROPERTIES PASS_REGULAR_EXPRESSION
                     "fig5b_ideal: ok.*s wall time.*error [-0-9.e]+ m \\(measured\\).*drift [-0-9.e]+ m/s")
add_test(NAME cli.reproduce COMMAND ${PA} reproduce -o ${CLI_WORK}/reproduce --overwrite)
set_tests_properties(cli.reproduce PROPERTIES PASS_REGULAR_EXPRESSION "report: "
                     FIXTURES_SETUP reproduced)
# Issue 14: the paper's figures as reproduce wrote them, checked on what they drew.
add_test(NAME cli.reproduce_figures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/paper_figures.py
          ${CLI_WORK}/reproduce ${PROJECT_SOURCE_DIR}/experiments/configs)
set_tests_properties(cli.reproduce_figures PROPERTIES FIXTURES_REQUIRED reproduced)
add_test(NAME cli.bad_config_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|run|${CMAKE_CURRENT_SOURCE_DIR}/experiments/bad_configs/11_negative_pole.yaml|-o|${CLI_WORK}/bad
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/bad/bad.h5 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.existing_result_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|run|${PROJECT_SOURCE_DIR}/experiments/configs/fig5b_ideal.yaml|-o|${CLI_WORK}/run
  -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.existing_result_exit_2 PROPERTIES DEPENDS cli.run)
set_tests_properties(cli.bad_config_exit_2 PROPERTIES PASS_REGULAR_EXPRESSION "controller.pole")
set_tests_properties(cli.existing_result_exit_2 PROPERTIES PASS_REGULAR_EXPRESSION "overwrite")
add_test(NAME cli.unknown_option_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|run|--no-such-option -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.singularity COMMAND ${PA} singularity -o ${CLI_WORK}/sing/paper.h5 --overwrite --grid 61)
set_tests_properties(cli.singularity PROPERTIES PASS_REGULAR_EXPRESSION "2 choices")
add_test(NAME cli.fit_log COMMAND ${PA} run ${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml
                                   -o ${CLI_WORK}/fit --overwrite)
add_test(NAME cli.fit COMMAND ${PA} fit ${CLI_WORK}/fit/excite_ideal.h5
                               --model ${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml
                               --params m2,D1,JM --cutoff 30 -o ${CLI_WORK}/fit/identified --overwrite)
set_tests_properties(cli.fit PROPERTIES DEPENDS cli.fit_log PASS_REGULAR_EXPRESSION "model -> ")
add_test(NAME cli.fit_not_identifiable_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|fit|${CLI_WORK}/fit/excite_ideal.h5|--model|${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml|--params|m1,m2,D1,JM|-o|${CLI_WORK}/fit/split
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/fit/split.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.fit_not_identifiable_exit_2 PROPERTIES DEPENDS cli.fit_log PASS_REGULAR_EXPRESSION "not separately identifiable")
add_test(NAME cli.fit_missing_dataset_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|fit|${CLI_WORK}/sing/paper.h5|--model|${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml
  -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.fit_missing_dataset_exit_2 PROPERTIES DEPENDS cli.singularity PASS_REGULAR_EXPRESSION "schema")

# `passivearm import` and the data/ example.
add_test(NAME data.walkthrough COMMAND ${CMAKE_COMMAND} -DPA=${PA}
  -DDATA=${PROJECT_SOURCE_DIR}/data/lab_arm -DWORK=${CLI_WORK}/walkthrough
  -P ${CMAKE_CURRENT_SOURCE_DIR}/data_walkthrough.cmake)
add_test(NAME data.real_arm_walkthrough COMMAND ${CMAKE_COMMAND} -DPA=${PA}
  -DDATA=${PROJECT_SOURCE_DIR}/data/double_pendulum_c0 -DWORK=${CLI_WORK}/real_arm
  -P ${CMAKE_CURRENT_SOURCE_DIR}/data_real_arm.cmake)
file(WRITE ${CLI_WORK}/bad_import.csv "t_ms,shoulder_deg,shoulder_current_A,elbow_deg,elbow_brake\n0,0,0,0,1\n2,0,x,0,1\n")
file(WRITE ${CLI_WORK}/half_brake.csv "t_ms,shoulder_deg,shoulder_current_A,elbow_deg,elbow_brake\n0,0,0,0,1\n2,0,0,0,0.5\n")
add_test(NAME cli.import_half_brake_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|import|${CLI_WORK}/half_brake.csv|--map|${PROJECT_SOURCE_DIR}/data/lab_arm/map.yaml|-o|${CLI_WORK}/half_brake.h5
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/half_brake.h5 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.import_half_brake_exit_2 PROPERTIES PASS_REGULAR_EXPRESSION "half_brake.csv:3:5: .*got 0.5")
add_test(NAME cli.import_bad_cell_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|import|${CLI_WORK}/bad_import.csv|--map|${PROJECT_SOURCE_DIR}/data/lab_arm/map.yaml|-o|${CLI_WORK}/bad_import.h5
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/bad_import.h5 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.import_bad_cell_exit_2 PROPERTIES PASS_REGULAR_EXPRESSION "bad_import.csv:3:3")
add_test(NAME cli.fit_bad_encoder_offset_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|fit|${CLI_WORK}/fit/excite_ideal.h5|--model|${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml|--params|m2|--encoder-offset|q7|-o|${CLI_WORK}/fit/bad_offset
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/fit/bad_offset.h5 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.fit_bad_encoder_offset_exit_2 PROPERTIES DEPENDS cli.fit_log PASS_REGULAR_EXPRESSION "encoder-offset")
add_test(NAME cli.fit_smoothing_with_output_error_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|fit|${CLI_WORK}/fit/excite_ideal.h5|--model|${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml|--params|m2|--estimate-coulomb-smoothing|--method|output|-o|${CLI_WORK}/fit/smoothing_oe
  -DEXPECT=2 -DNO_FILE=${CLI_WORK}/fit/smoothing_oe.h5 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.fit_smoothing_with_output_error_exit_2 PROPERTIES DEPENDS cli.fit_log
                     PASS_REGULAR_EXPRESSION "estimate-coulomb-smoothing")
add_test(NAME cli.fit_failed_run_log_log COMMAND ${PA} run
  ${PROJECT_SOURCE_DIR}/experiments/configs/singular_crossing_stop.yaml -o ${CLI_WORK}/fit --overwrite)
set_tests_properties(cli.fit_failed_run_log_log PROPERTIES WILL_FAIL TRUE)  # exit 1: the run stops
add_test(NAME cli.fit_warns_on_a_failed_run_log COMMAND ${PA} fit
  ${CLI_WORK}/fit/singular_crossing_stop.h5 --model ${PROJECT_SOURCE_DIR}/experiments/configs/singular_crossing_stop.yaml
  --params m2 -o ${CLI_WORK}/fit/from_failed --overwrite)
set_tests_properties(cli.fit_warns_on_a_failed_run_log PROPERTIES DEPENDS cli.fit_failed_run_log_log
  PASS_REGULAR_EXPRESSION "warning: .*singular_crossing_stop.h5: the run that wrote it ended with status 'dynamic singularity'")
passivearm_test(adaptive_tests
  SOURCES adaptive/estimator_test.cpp adaptive/adaptive_controller_test.cpp
  LIBS passivearm::adaptive)
passivearm_test(adaptive_no_allocation_tests
  SOURCES adaptive/no_allocation_test.cpp support/alloc_counter.cpp
  LIBS passivearm::adaptive)

# `passivearm sweep` and `table` from the command line; the MPI sweep when built with MPI.
add_test(NAME cli.sweep COMMAND ${PA} sweep ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
                               -j 2 -o ${CLI_WORK}/sweep)
set_tests_properties(cli.sweep PROPERTIES PASS_REGULAR_EXPRESSION "8 runs")
add_test(NAME cli.table COMMAND ${PA} table ${CLI_WORK}/sweep --by plant.tip_mass)
set_tests_properties(cli.table PROPERTIES DEPENDS cli.sweep
                     PASS_REGULAR_EXPRESSION "\\| nominal \\|.*\\| tipload \\|")
add_test(NAME cli.table_existing_output_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|table|${CLI_WORK}/sweep|-o|${CLI_WORK}/sweep/summary.csv -DEXPECT=2
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.table_existing_output_exit_2 PROPERTIES DEPENDS cli.sweep
                     PASS_REGULAR_EXPRESSION "overwrite")
add_test(NAME cli.table_bad_by_exit_2 COMMAND ${CMAKE_COMMAND}
  -DCMD=${PA}|table|${CLI_WORK}/sweep|--by|nope -DEXPECT=2
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.table_bad_by_exit_2 PROPERTIES DEPENDS cli.sweep PASS_REGULAR_EXPRESSION "--by")
if(PASSIVEARM_WITH_MPI)
  find_program(PASSIVEARM_MPIRUN NAMES mpirun mpiexec REQUIRED)
  add_test(NAME cli.sweep_mpi_2_ranks COMMAND ${CMAKE_COMMAND} -DPA=${PA}
    -DMPIRUN=${PASSIVEARM_MPIRUN} -DSWEEP=${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
    -DWORK=${CLI_WORK}/sweep_mpi -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.cmake)
endif()
add_test(NAME cli.fit_validate COMMAND ${PA} fit ${CLI_WORK}/fit/excite_ideal.h5
                                        --model ${PROJECT_SOURCE_DIR}/experiments/configs/excite_ideal.yaml
                                        --params m2,D1,JM --validate ${CLI_WORK}/fit/excite_ideal.h5
                                        -o ${CLI_WORK}/fit/validated --overwrite)
set_tests_properties(cli.fit_validate PROPERTIES DEPENDS cli.fit_log
                     PASS_REGULAR_EXPRESSION "validation on held-back data.*tau1")
add_subdirectory(fuzz)

# Issue 14: `plot` on every shipped config's result, a fit, a sweep, a table and a map, and
# `animate` on one run; each figure's record checked against the file's data.
add_test(NAME cli.plot_everything
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/plots.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs
          ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/plots_work)
add_test(NAME cli.budget
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/budget_cli.py
          $<TARGET_FILE:passivearm> ${PROJECT_SOURCE_DIR}/experiments/configs
          ${CMAKE_CURRENT_BINARY_DIR}/budget_work)
add_test(NAME experiments.resume_older_file
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/resume_older_file.py
          $<TARGET_FILE:passivearm> ${CMAKE_CURRENT_SOURCE_DIR}/experiments/sweeps/mpi_small.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/resume_older_work)

# Issue 19: the Python module's tests (pytest, Debian's python3-pytest) against the CLI's files.
if(PASSIVEARM_PYTHON)
  add_test(NAME python.pytest
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/experiments/python:${CMAKE_CURRENT_SOURCE_DIR}/python;PASSIVEARM_CLI=$<TARGET_FILE:passivearm>;PASSIVEARM_CONFIGS=${PROJECT_SOURCE_DIR}/experiments/configs;PASSIVEARM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
