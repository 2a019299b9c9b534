# The Python package `revolvec`: the front end, the JIT-compiled rewards and
# the task simulators for numpy and torch users (docs/python.md). The
# extension module `revolvec._core` (pybind11) is built against Debian's
# /usr/bin/python3, the interpreter that has numpy and torch, and placed
# beside the package's Python files in <build>/python/revolvec, so
# `PYTHONPATH=build/python python3 -c "import revolvec"` works after
# scripts/build.sh. `cmake --install` copies the package into the prefix's
# site-packages. It links the compiler, the runtime and the simulators, not
# LibTorch (whose static initialisation costs most of a second).
set(Python3_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "The Python the package is built for")
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(package_dir "${CMAKE_BINARY_DIR}/python/revolvec")
pybind11_add_module(revolvec_python MODULE
  module.cpp
  py_errors.cpp
  py_program.cpp
  py_inputs.cpp
  py_reward.cpp
  py_task.cpp)
set_target_properties(revolvec_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${package_dir}")
target_include_directories(revolvec_python PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(revolvec_python PRIVATE rv_compiler rv_envs rv_runtime rv_environments)
revolvec_warnings(revolvec_python)

# The package's Python files, copied beside the module on every build.
file(GLOB package_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/revolvec/*.py")
set(copied "")
foreach(source ${package_sources})
  get_filename_component(name "${source}" NAME)
  add_custom_command(OUTPUT "${package_dir}/${name}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${source}" "${package_dir}/${name}"
    DEPENDS "${source}" VERBATIM)
  list(APPEND copied "${package_dir}/${name}")
endforeach()
add_custom_target(revolvec_python_files ALL DEPENDS ${copied})
add_dependencies(revolvec_python revolvec_python_files)

# Installed into the prefix's site-packages (lib/python3.X/site-packages).
set(REVOLVEC_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages" CACHE STRING
  "Where `cmake --install` puts the revolvec package, relative to the prefix")
install(TARGETS revolvec_python LIBRARY DESTINATION "${REVOLVEC_PYTHON_INSTALL_DIR}/revolvec")
install(FILES ${package_sources} DESTINATION "${REVOLVEC_PYTHON_INSTALL_DIR}/revolvec")
