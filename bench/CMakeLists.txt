# Performance targets live here (Release build): bench_<module>.
add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE passivearm::core benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE passivearm::identification passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
target_compile_definitions(bench_fit PRIVATE PASSIVEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_adaptive bench_adaptive.cpp)
target_link_libraries(bench_adaptive PRIVATE passivearm::adaptive benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_plot bench_plot.cpp)
target_link_libraries(bench_plot PRIVATE passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
# The 10 s Fig. 5a run in a file that also builds in older trees (scripts/bench-against-commit.sh).
add_executable(bench_against_commit against_commit.cpp)
target_link_libraries(bench_against_commit PRIVATE passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
# The peers (cmake/peer_libraries.cmake): without one, its rows are left out. Their laws and
# chains are shared with the tests (tests/support: peer_law.hpp, kdl_law.hpp, kdl_chain.hpp).
# MuJoCo (bench/mujoco_arm.hpp):
if(TARGET passivearm_peer_mujoco)
  foreach(target bench_controller bench_plant)
    target_link_libraries(${target} PRIVATE passivearm_peer_mujoco)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  endforeach()
endif()
# KDL (tests/support/kdl_law.hpp):
if(TARGET passivearm_peer_kdl)
  target_link_libraries(bench_controller PRIVATE passivearm_peer_kdl)
  target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Embed QUIET)
if(PASSIVEARM_PYTHON AND Python3_Development.Embed_FOUND)
  # Steps the bound law from an embedded interpreter; needs the module built.
  find_package(pybind11 CONFIG REQUIRED)
  add_executable(bench_python bench_python.cpp)
  target_link_libraries(bench_python PRIVATE passivearm::experiments pybind11::embed
                        benchmark::benchmark ${PASSIVEARM_WARNINGS})
  target_compile_definitions(bench_python PRIVATE
    PASSIVEARM_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/experiments/python")
  add_dependencies(bench_python _passivearm)
endif()
