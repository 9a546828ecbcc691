# The Python module `passivearm` (pybind11): experiments/python/passivearm/ (pure Python) plus
# _passivearm (bindings/), staged in the build tree as <build>/experiments/python/passivearm so
# that PYTHONPATH=<build>/experiments/python imports it, and installed into Debian's
# dist-packages under the install prefix.
pybind11_add_module(_passivearm MODULE NO_EXTRAS  # no LTO: the link stays fast and quiet
  bindings/module.cpp
  bindings/model_bindings.cpp
  bindings/control_bindings.cpp
  bindings/adaptive_bindings.cpp
  bindings/experiment_bindings.cpp)
target_link_libraries(_passivearm PRIVATE passivearm::experiments ${PASSIVEARM_WARNINGS})
set(PASSIVEARM_PYTHON_STAGE ${CMAKE_CURRENT_BINARY_DIR}/passivearm)
set_target_properties(_passivearm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PASSIVEARM_PYTHON_STAGE})
set(_package_files __init__.py _passivearm.pyi py.typed)
set(_staged)
foreach(f ${_package_files})
  add_custom_command(OUTPUT ${PASSIVEARM_PYTHON_STAGE}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/passivearm/${f}
            ${PASSIVEARM_PYTHON_STAGE}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/passivearm/${f}
    COMMENT "Staging passivearm/${f}")
  list(APPEND _staged ${PASSIVEARM_PYTHON_STAGE}/${f})
endforeach()
add_custom_target(passivearm_python_package ALL DEPENDS ${_staged})
add_dependencies(_passivearm passivearm_python_package)
# Debian's interpreter looks in <prefix>/lib/python3/dist-packages; relative, so that
# `cmake --install --prefix P` puts the package under P.
set(PASSIVEARM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where (relative to the install prefix) the passivearm Python package goes")
install(TARGETS _passivearm LIBRARY DESTINATION ${PASSIVEARM_PYTHON_INSTALL_DIR}/passivearm)
install(FILES passivearm/__init__.py passivearm/_passivearm.pyi passivearm/py.typed
        DESTINATION ${PASSIVEARM_PYTHON_INSTALL_DIR}/passivearm)
