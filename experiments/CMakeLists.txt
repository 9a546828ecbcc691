# passivearm::experiments — everything a user touches: YAML configs, HDF5 results, the runner,
# metrics, the report, and the passivearm CLI. The only module that knows YAML, HDF5 and CLI11.
add_library(passivearm_experiments
  src/adaptive_law.cpp
  src/adaptive_study.cpp
  src/budget.cpp
  src/io/atomic_write.cpp
  src/io/config_yaml.cpp
  src/io/csv_log.cpp
  src/experiment.cpp
  src/fit_command.cpp
  src/io/h5_writer.cpp
  src/log_conversion.cpp
  src/metrics.cpp
  src/plot_command.cpp
  src/prediction.cpp
  src/reproduce.cpp
  src/io/result_file.cpp
  src/robustness_study.cpp
  src/runner.cpp
  src/sha256.cpp
  src/singularity_file.cpp
  src/sweep.cpp
  src/sweep_expand.cpp
  src/sweep_mpi.cpp
  src/sweep_pool.cpp
  src/sweep_spec.cpp
  src/sweep_summary.cpp
  src/table.cpp
  src/io/yaml_archive.cpp
)
add_library(passivearm::experiments ALIAS passivearm_experiments)
# MPI for `passivearm sweep` across ranks: on when found (Debian's OpenMPI), off with
# -DPASSIVEARM_WITH_MPI=OFF; the build works either way.
find_package(MPI COMPONENTS C QUIET)
option(PASSIVEARM_WITH_MPI "Build the MPI sweep" ${MPI_C_FOUND})
if(PASSIVEARM_WITH_MPI)
  find_package(MPI COMPONENTS C REQUIRED)
  target_link_libraries(passivearm_experiments PRIVATE MPI::MPI_C)
  # The C API only (OpenMPI's deprecated C++ bindings would need another library).
  target_compile_definitions(passivearm_experiments PRIVATE PASSIVEARM_WITH_MPI=1
                             OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
find_package(Threads REQUIRED)
target_link_libraries(passivearm_experiments PRIVATE Threads::Threads)
set_target_properties(passivearm_experiments PROPERTIES EXPORT_NAME experiments)
target_include_directories(passivearm_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(passivearm_experiments
  PUBLIC passivearm::core passivearm::sim passivearm::identification passivearm::adaptive ${PASSIVEARM_YAML}
  PRIVATE hdf5::hdf5_cpp hdf5::hdf5 ${PASSIVEARM_WARNINGS})
target_compile_definitions(passivearm_experiments PRIVATE
  PASSIVEARM_VERSION="${PROJECT_VERSION}"
  PASSIVEARM_SOURCE_CONFIGS="${CMAKE_CURRENT_SOURCE_DIR}/configs"
  PASSIVEARM_INSTALLED_CONFIGS="${CMAKE_INSTALL_FULL_DATADIR}/passivearm/configs"
  PASSIVEARM_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python"
  PASSIVEARM_INSTALLED_PYTHON="${CMAKE_INSTALL_FULL_DATADIR}/passivearm/python")

add_executable(passivearm cli/main.cpp)
target_link_libraries(passivearm PRIVATE passivearm::experiments CLI11::CLI11 hdf5::hdf5_cpp hdf5::hdf5 ${PASSIVEARM_WARNINGS})

# The Python module (on when Debian's python3-dev and pybind11-dev are found; off under the
# sanitizers, whose runtime an ordinary interpreter does not load).
# Debian's interpreter (the one with numpy and h5py), not whichever python3 is first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(_passivearm_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT PASSIVEARM_SANITIZE AND NOT PASSIVEARM_FUZZ)
  set(_passivearm_python_default ON)
endif()
option(PASSIVEARM_PYTHON "Build the passivearm Python module (pybind11)" ${_passivearm_python_default})
if(PASSIVEARM_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

install(TARGETS passivearm_experiments EXPORT passivearm-experiments
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS passivearm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/passivearm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/passivearm/configs)
install(DIRECTORY sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/passivearm/sweeps)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/passivearm/data)
install(DIRECTORY python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/passivearm/python
        FILES_MATCHING PATTERN "*.py"
        PATTERN "bindings" EXCLUDE PATTERN "passivearm" EXCLUDE PATTERN "__pycache__" EXCLUDE)
