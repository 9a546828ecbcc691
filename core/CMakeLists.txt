# passivearm::core — physics, control laws and the simulated plant. Depends on Eigen and
# SUNDIALS (the plant's integrators) only: no YAML, HDF5 or CLI.
add_library(passivearm_core
  src/base_parameters.cpp
  src/brake_engaged_controller.cpp
  src/chain_description.cpp
  src/controller.cpp
  src/dynamics.cpp
  src/error.cpp
  src/excitation.cpp
  src/feedback_options.cpp
  src/joint_space_controller.cpp
  src/link_states.cpp
  src/model.cpp
  src/momentum_regressor.cpp
  src/operational_controller.cpp
  src/operational_coordinates.cpp
  src/parameters.cpp
  src/per_joint.cpp
  src/pid.cpp
  src/point_to_point.cpp
  src/random.cpp
  src/regressor.cpp
  src/sim/actuator.cpp
  src/sim/brake_schedule.cpp
  src/sim/deviation_rhs.cpp
  src/sim/digital_loop.cpp
  src/sim/ode_integrator.cpp
  src/sim/plant.cpp
  src/sim/recording.cpp
  src/sim/runge_kutta.cpp
  src/sim/serial_vector_ops.cpp
  src/sim/sensors.cpp
  src/singularity_guard.cpp
  src/singularity_map.cpp
  src/singularity_measure.cpp
  src/small_lu.cpp
  src/trajectory.cpp
)
add_library(passivearm::core ALIAS passivearm_core)
set_target_properties(passivearm_core PROPERTIES EXPORT_NAME core OUTPUT_NAME passivearm_core)
target_include_directories(passivearm_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(passivearm_core PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolnewton SUNDIALS::sunnonlinsolfixedpoint
          ${PASSIVEARM_WARNINGS})

install(TARGETS passivearm_core EXPORT passivearmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/passivearm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
