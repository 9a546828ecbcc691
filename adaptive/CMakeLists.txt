# passivearm::adaptive — online estimation of θ for the control laws (uses core only).
add_library(passivearm_adaptive
  src/adaptive_controller.cpp
  src/estimator.cpp
  src/filtered_regression.cpp
  src/gradient_estimator.cpp
  src/recursive_least_squares.cpp
)
add_library(passivearm::adaptive ALIAS passivearm_adaptive)
set_target_properties(passivearm_adaptive PROPERTIES EXPORT_NAME adaptive)
target_include_directories(passivearm_adaptive PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(passivearm_adaptive PUBLIC passivearm::core PRIVATE ${PASSIVEARM_WARNINGS})
install(TARGETS passivearm_adaptive EXPORT passivearm-adaptive
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/passivearm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
