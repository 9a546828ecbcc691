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
