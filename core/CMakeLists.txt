# passivearm's core, in three layers, each its own target; a layer sees only the include
# folders of the layers below it, so an include that points upwards does not compile.
#   model    chain, dynamics, regressors, parameters, coordinates (Eigen only)
#   control  the control laws, the Supervisor, brake schedules, references (model)
#   sim      the SUNDIALS plant, integrators, sensors, actuator, the digital loop (control)
# passivearm::core is model + control: what a sample loop on a real arm needs, Eigen only.

# One layer: sources from src/, public headers in include/passivearm/<layer>/.
function(passivearm_layer layer)
  cmake_parse_arguments(L "" "COMPONENT" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND ${layer}/src/)
  add_library(passivearm_${layer} ${L_SOURCES})
  add_library(passivearm::${layer} ALIAS passivearm_${layer})
  set_target_properties(passivearm_${layer} PROPERTIES EXPORT_NAME ${layer}
                                                       OUTPUT_NAME passivearm_${layer})
  target_include_directories(passivearm_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${layer}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(passivearm_${layer} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE}
                                                                       ${PASSIVEARM_WARNINGS})
  install(TARGETS passivearm_${layer} EXPORT passivearm-${L_COMPONENT}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${layer}/include/passivearm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

passivearm_layer(model
  SOURCES base_parameters.cpp chain_description.cpp dynamics.cpp error.cpp link_states.cpp
          model.cpp momentum_regressor.cpp operational_coordinates.cpp parameters.cpp
          operational_coupling.cpp per_joint.cpp random.cpp regressor.cpp singularity_measure.cpp
          recursive_operational.cpp small_lu.cpp articulated_dynamics.cpp
  COMPONENT core
  PUBLIC Eigen3::Eigen)

passivearm_layer(control
  SOURCES brake_engaged_controller.cpp brake_schedule.cpp controller.cpp excitation.cpp
          feedback_options.cpp joint_space_controller.cpp operational_controller.cpp pid.cpp
          point_to_point.cpp singularity_guard.cpp singularity_map.cpp supervisor.cpp
          trajectory.cpp
  COMPONENT core
  PUBLIC passivearm::model)

if(PASSIVEARM_BUILD_SIM)
  passivearm_layer(sim
    SOURCES actuator.cpp continued_restarts.cpp dense_solver_ops.cpp deviation_rhs.cpp
            digital_loop.cpp fixed_point_solver_ops.cpp ode_integrator.cpp plant.cpp recording.cpp
            runge_kutta.cpp sensors.cpp serial_vector_ops.cpp
    COMPONENT sim
    PUBLIC passivearm::control
    PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
            SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolnewton SUNDIALS::sunnonlinsolfixedpoint)
endif()

add_library(passivearm_core INTERFACE)
add_library(passivearm::core ALIAS passivearm_core)
set_target_properties(passivearm_core PROPERTIES EXPORT_NAME core)
target_link_libraries(passivearm_core INTERFACE passivearm::model passivearm::control)
install(TARGETS passivearm_core EXPORT passivearm-core)
