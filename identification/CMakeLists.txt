# passivearm::identification — offline fits of θ from logs (Ceres). Uses the model layer, and
# sim's fixed-step RK4 for the output-error simulation.
add_library(passivearm_identification
  src/equation_error.cpp
  src/log.cpp
  src/output_error.cpp
  src/regression_rows.cpp
  src/residual_correlation.cpp
)
add_library(passivearm::identification ALIAS passivearm_identification)
set_target_properties(passivearm_identification PROPERTIES EXPORT_NAME identification)
target_include_directories(passivearm_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(passivearm_identification PUBLIC passivearm::model
  PRIVATE passivearm::sim Ceres::ceres ${PASSIVEARM_WARNINGS})
install(TARGETS passivearm_identification EXPORT passivearm-identification
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/passivearm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
