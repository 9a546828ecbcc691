# Fuzz targets for every reader of user files: config, model file, sweep, CSV + map, HDF5 log.
# In every build each target is also linked with replay_main.cpp and replays its seeds (the
# shipped files) and its past findings (findings/TARGET/) as an ordinary test. With
# -DPASSIVEARM_FUZZ=ON (clang) they are libFuzzer binaries instead; scripts/fuzz.sh runs each for
# a bounded time.
set(FUZZ_SEEDS_config ${PROJECT_SOURCE_DIR}/experiments/configs
    ${PROJECT_SOURCE_DIR}/tests/experiments/bad_configs)
set(FUZZ_SEEDS_model_file ${PROJECT_SOURCE_DIR}/data/lab_arm/nominal.yaml
    ${PROJECT_SOURCE_DIR}/data/double_pendulum_c0/lab_model.yaml
    ${PROJECT_SOURCE_DIR}/tests/experiments/bad_configs/models)
set(FUZZ_SEEDS_sweep ${PROJECT_SOURCE_DIR}/experiments/sweeps
    ${PROJECT_SOURCE_DIR}/tests/experiments/sweeps)
set(FUZZ_SEEDS_csv_import ${CMAKE_CURRENT_SOURCE_DIR}/seeds/csv_import)
set(FUZZ_SEEDS_log ${CMAKE_CURRENT_SOURCE_DIR}/seeds/log)

foreach(t config model_file sweep csv_import log)
  if(PASSIVEARM_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzz.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz.replay_${t} COMMAND fuzz_${t} ${FUZZ_SEEDS_${t}}
                                           ${CMAKE_CURRENT_SOURCE_DIR}/findings/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE passivearm::experiments ${PASSIVEARM_WARNINGS})
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(fuzz_${t} PRIVATE PASSIVEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(fuzz_log PRIVATE hdf5::hdf5)  # writes the log it then reads
