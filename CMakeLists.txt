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

option(PASSIVEARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PASSIVEARM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

include(GNUInstallDirs)

# Every dependency is a Debian 12 package (scripts/setup-debian.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode arkode nvecserial sunmatrixdense
             sunlinsoldense sunnonlinsolnewton sunnonlinsolfixedpoint)
find_package(Ceres 2.1 REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)
if(TARGET yaml-cpp::yaml-cpp)
  set(PASSIVEARM_YAML yaml-cpp::yaml-cpp)
else()
  set(PASSIVEARM_YAML yaml-cpp)
endif()

add_library(passivearm_warnings INTERFACE)
target_compile_options(passivearm_warnings INTERFACE -Wall -Wextra)
# Build-only: keeps the warning flags out of the exported targets.
set(PASSIVEARM_WARNINGS $<BUILD_INTERFACE:passivearm_warnings>)

add_subdirectory(core)
add_subdirectory(identification)
add_subdirectory(adaptive)
add_subdirectory(experiments)

if(PASSIVEARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(PASSIVEARM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Exported package: find_package(passivearm) gives passivearm::core.
include(CMakePackageConfigHelpers)
install(EXPORT passivearmTargets NAMESPACE passivearm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
configure_package_config_file(cmake/passivearmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/passivearmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/passivearmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passivearm)
