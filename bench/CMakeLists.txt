# Performance targets live here (Release build): bench_<module>.
add_executable(bench_controller bench_controller.cpp)
target_link_libraries(bench_controller PRIVATE passivearm::core benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE passivearm::identification passivearm::experiments benchmark::benchmark ${PASSIVEARM_WARNINGS})
add_executable(bench_adaptive bench_adaptive.cpp)
target_link_libraries(bench_adaptive PRIVATE passivearm::adaptive benchmark::benchmark ${PASSIVEARM_WARNINGS})
