cmake_minimum_required(VERSION 3.25)
project(passivearm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Components, each with the dependencies it needs (every one a Debian 12 package,
# scripts/setup-debian.sh): core (model + control: Eigen), sim (SUNDIALS), identification
# (Ceres), adaptive, experiments (the CLI: sim, identification, adaptive, yaml-cpp, HDF5,
# CLI11). Tests need every component; benchmarks are built when Google Benchmark is found.
option(PASSIVEARM_BUILD_SIM "Build passivearm::sim (SUNDIALS)" ON)
option(PASSIVEARM_BUILD_IDENTIFICATION "Build passivearm::identification (Ceres)" ON)
option(PASSIVEARM_BUILD_ADAPTIVE "Build passivearm::adaptive" ON)
option(PASSIVEARM_BUILD_EXPERIMENTS "Build passivearm::experiments and the passivearm CLI" ON)
option(PASSIVEARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PASSIVEARM_BUILD_BENCHMARKS "Build the Google Benchmark targets (when found)" ON)
set(PASSIVEARM_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address;undefined (empty: none)")
option(PASSIVEARM_FUZZ "Build tests/fuzz as libFuzzer binaries (clang; add PASSIVEARM_SANITIZE)" OFF)
if(PASSIVEARM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PASSIVEARM_FUZZ: expected the clang compiler (CXX=clang++), got "
                      "${CMAKE_CXX_COMPILER_ID}")
endif()
if(PASSIVEARM_BUILD_EXPERIMENTS AND NOT (PASSIVEARM_BUILD_SIM AND PASSIVEARM_BUILD_IDENTIFICATION
                                         AND PASSIVEARM_BUILD_ADAPTIVE))
  message(FATAL_ERROR "PASSIVEARM_BUILD_EXPERIMENTS: expected sim, identification and adaptive "
                      "on (PASSIVEARM_BUILD_SIM/IDENTIFICATION/ADAPTIVE), got one of them off")
endif()
if(PASSIVEARM_BUILD_IDENTIFICATION AND NOT PASSIVEARM_BUILD_SIM)
  message(FATAL_ERROR "PASSIVEARM_BUILD_IDENTIFICATION: expected PASSIVEARM_BUILD_SIM on (output "
                      "error integrates with sim's RK4), got it off")
endif()
if(PASSIVEARM_BUILD_TESTS AND NOT PASSIVEARM_BUILD_EXPERIMENTS)
  message(STATUS "passivearm: tests need every component; PASSIVEARM_BUILD_TESTS turned off")
  set(PASSIVEARM_BUILD_TESTS OFF)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
set(PASSIVEARM_COMPONENTS core)
if(PASSIVEARM_BUILD_SIM)
  find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode arkode nvecserial sunmatrixdense
               sunlinsoldense sunnonlinsolnewton sunnonlinsolfixedpoint)
  list(APPEND PASSIVEARM_COMPONENTS sim)
endif()
if(PASSIVEARM_BUILD_IDENTIFICATION)
  find_package(Ceres 2.1 REQUIRED)
  list(APPEND PASSIVEARM_COMPONENTS identification)
endif()
if(PASSIVEARM_BUILD_ADAPTIVE)
  list(APPEND PASSIVEARM_COMPONENTS adaptive)
endif()
if(PASSIVEARM_BUILD_EXPERIMENTS)
  find_package(HDF5 1.10 REQUIRED COMPONENTS C CXX)
  find_package(yaml-cpp 0.7 REQUIRED)
  find_package(CLI11 2.1 REQUIRED CONFIG)
  if(TARGET yaml-cpp::yaml-cpp)
    set(PASSIVEARM_YAML yaml-cpp::yaml-cpp)
  else()
    set(PASSIVEARM_YAML yaml-cpp)
  endif()
  list(APPEND PASSIVEARM_COMPONENTS experiments)
endif()

if(PASSIVEARM_SANITIZE)
  list(JOIN PASSIVEARM_SANITIZE "," _passivearm_sanitizers)
  add_compile_options(-fsanitize=${_passivearm_sanitizers} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_passivearm_sanitizers})
  # Under ASan, Eigen switches to its own aligned allocator (Memory.h), while Ceres' library,
  # built without it, frees the same inline Eigen code's blocks with plain free(): a "bad-free"
  # in Ceres' covariance. glibc's malloc is 16-byte aligned on x86-64, so keep Eigen on it.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(PASSIVEARM_FUZZ)
  # Coverage for libFuzzer in every library; only the fuzz_* executables link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_library(passivearm_warnings INTERFACE)
target_compile_options(passivearm_warnings INTERFACE -Wall -Wextra)
# Build-only: keeps the warning flags out of the exported targets.
set(PASSIVEARM_WARNINGS $<BUILD_INTERFACE:passivearm_warnings>)

add_subdirectory(core)
include(cmake/peer_libraries.cmake)
if(PASSIVEARM_BUILD_IDENTIFICATION)
  add_subdirectory(identification)
endif()
if(PASSIVEARM_BUILD_ADAPTIVE)
  add_subdirectory(adaptive)
endif()
if(PASSIVEARM_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()

if(PASSIVEARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(PASSIVEARM_BUILD_BENCHMARKS AND PASSIVEARM_BUILD_EXPERIMENTS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "passivearm: Google Benchmark not found, no bench_* targets")
  endif()
endif()

# Exported package, one targets file per component: find_package(passivearm COMPONENTS core)
# needs Eigen only; without COMPONENTS every installed component is loaded.
include(CMakePackageConfigHelpers)
foreach(component IN LISTS PASSIVEARM_COMPONENTS)
  install(EXPORT passivearm-${component} NAMESPACE passivearm::
          FILE passivearm-${component}-targets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
endforeach()
configure_package_config_file(cmake/passivearmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/passivearmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
