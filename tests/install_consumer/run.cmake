# Installs the build tree into a scratch prefix, then builds and runs, against it, a consumer
# and the README's sample loop, with find_package(passivearm COMPONENTS core) while SUNDIALS,
# Ceres, HDF5 and yaml-cpp are hidden: core must need Eigen only.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()

file(READ ${README} readme)
string(FIND "${readme}" "<!-- sample-loop:begin -->\n```cpp\n" begin)
string(FIND "${readme}" "```\n<!-- sample-loop:end -->" end)
if(begin LESS 0 OR end LESS begin)
  message(FATAL_ERROR "README.md: expected a cpp block between the sample-loop markers, got none")
endif()
math(EXPR begin "${begin} + 34")
math(EXPR length "${end} - ${begin}")
string(SUBSTRING "${readme}" ${begin} ${length} sample_loop)
file(WRITE ${WORK_DIR}/sample_loop.cpp "${sample_loop}")

execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                        -DSAMPLE_LOOP=${WORK_DIR}/sample_loop.cpp
                        -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}\n${out}")
endif()
foreach(program consumer sample_loop)
  execute_process(COMMAND ${WORK_DIR}/build/${program} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${program} failed: ${rc}")
  endif()
endforeach()

# The Python module from the install prefix (when built): importable there, and it runs a config.
file(GLOB installed_module ${WORK_DIR}/prefix/lib/python3/dist-packages/passivearm/_passivearm*.so)
if(installed_module)
  get_filename_component(source_dir ${README} DIRECTORY)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${WORK_DIR}/prefix/lib/python3/dist-packages
            /usr/bin/python3 -c
            "import passivearm, sys; assert passivearm.__file__.startswith(sys.argv[1]), passivearm.__file__; r = passivearm.run(sys.argv[2]); assert r.status == 'ok', r.status; print('installed module ok')"
            ${WORK_DIR}/prefix ${source_dir}/experiments/configs/fig5a_ideal.yaml
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python module failed: ${rc}\n${out}")
  endif()
endif()

# The installed CLI finds its own configs, sweeps and plotting scripts under the prefix it was
# installed to (not the configure-time prefix, not the source tree).
execute_process(COMMAND ${WORK_DIR}/prefix/bin/passivearm list RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
string(FIND "${out}" "configs (${WORK_DIR}/prefix/share/passivearm/configs" configs_at)
string(FIND "${out}" "sweeps (${WORK_DIR}/prefix/share/passivearm/sweeps" sweeps_at)
if(NOT rc EQUAL 0 OR configs_at LESS 0 OR sweeps_at LESS 0)
  message(FATAL_ERROR "installed passivearm list: expected the prefix's configs and sweeps, got "
                      "${rc}\n${out}")
endif()
execute_process(COMMAND ${WORK_DIR}/prefix/bin/passivearm run
                        ${WORK_DIR}/prefix/share/passivearm/configs/fig2_ptp_ideal.yaml
                        -o ${WORK_DIR}/runs RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${WORK_DIR}/prefix/bin/passivearm plot ${WORK_DIR}/runs/fig2_ptp_ideal.h5
                        -o ${WORK_DIR}/plots RESULT_VARIABLE plot_rc OUTPUT_VARIABLE out
                        ERROR_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT plot_rc EQUAL 0 OR NOT EXISTS ${WORK_DIR}/plots/fig2_ptp_ideal.png)
  message(FATAL_ERROR "the installed passivearm could not run and plot: ${rc} ${plot_rc}\n${out}")
endif()
