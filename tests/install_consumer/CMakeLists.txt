cmake_minimum_required(VERSION 3.25)
project(passivearm_consumer LANGUAGES CXX)
find_package(passivearm REQUIRED COMPONENTS core)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE passivearm::core)
# The README's sample loop, extracted by run.cmake.
add_executable(sample_loop ${SAMPLE_LOOP})
target_link_libraries(sample_loop PRIVATE passivearm::core)
