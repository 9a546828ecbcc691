# One test executable per module; the allocation counter replaces malloc, so it has its own.
function(passivearm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main ${PASSIVEARM_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

passivearm_test(core_tests
  SOURCES core/controllers_test.cpp core/dynamics_test.cpp core/model_test.cpp
          core/operational_coordinates_test.cpp core/regressor_test.cpp
          core/small_lu_test.cpp
  LIBS passivearm::core)
passivearm_test(core_sim_tests
  SOURCES core/sim/plant_test.cpp core/sim/sensors_test.cpp
  LIBS passivearm::core)
passivearm_test(experiments_tests
  SOURCES experiments/config_test.cpp experiments/run_test.cpp
  LIBS passivearm::experiments)
target_compile_definitions(experiments_tests PRIVATE
  PASSIVEARM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/experiments")
passivearm_test(core_no_allocation_tests
  SOURCES core/no_allocation_test.cpp support/alloc_counter.cpp
  LIBS passivearm::core)

# cmake --install, then a separate project that find_package(passivearm)s and links core.
add_test(NAME install.consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
