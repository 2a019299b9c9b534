# The tasks. rv_envs holds only the built-in tasks' schemas (the front end
# and the fuzzer need nothing else); rv_environments holds the task folders'
# reading and checking, the simulators, the registry, fitness and
# trajectories; rv_render draws them.
#
# The built-in tasks: one folder each (docs/tasks.md), and this the only
# list of them. Every data file of a folder (task.toml, schema.toml, *.rv,
# *.xml) is compiled into the binary; a folder's task.cmake, when it has
# one, adds its C++ (task_sources, render_sources) and names the functions
# the registry reaches it through (task_codes, renderer_codes).
set(REVOLVEC_TASKS driving humanoid door loop pendulum)

set(schema_files "")
set(task_files "")
set(task_sources "")
set(render_sources "")
set(task_codes "")
set(renderer_codes "")
foreach(task ${REVOLVEC_TASKS})
  set(dir "${CMAKE_CURRENT_SOURCE_DIR}/${task}")
  if(EXISTS "${dir}/schema.toml")
    list(APPEND schema_files "${task}=${dir}/schema.toml")
  endif()
  file(GLOB data CONFIGURE_DEPENDS "${dir}/*.toml" "${dir}/*.rv" "${dir}/*.xml")
  foreach(path ${data})
    get_filename_component(file "${path}" NAME)
    list(APPEND task_files "${task}/${file}=${path}")
  endforeach()
  if(EXISTS "${dir}/task.cmake")
    include("${dir}/task.cmake")
  endif()
endforeach()

revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp"
  NAMESPACE rv::envs FUNCTION embedded_schemas FILES ${schema_files})

add_library(rv_envs STATIC schemas.cpp "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp")
target_link_libraries(rv_envs PUBLIC rv_compiler)
revolvec_warnings(rv_envs)
set_target_properties(rv_envs PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(REVOLVEC_FUZZ)
  return()
endif()

revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_task_files.cpp"
  NAMESPACE rv::envs FUNCTION embedded_task_files FILES ${task_files})

# The registry's list of the task folders' code, in the order above.
function(revolvec_code_list output type header function names)
  set(body "// Generated from REVOLVEC_TASKS (envs/CMakeLists.txt): do not edit.\n#include \"${header}\"\n\n")
  string(APPEND body "namespace rv::envs {\n\n")
  foreach(name ${names})
    string(APPEND body "${type} ${name}();\n")
  endforeach()
  string(APPEND body "\nstd::vector<${type}> ${function}() {\n  std::vector<${type}> all;\n")
  foreach(name ${names})
    string(APPEND body "  all.push_back(${name}());\n")
  endforeach()
  string(APPEND body "  return all;\n}\n\n}  // namespace rv::envs\n")
  file(CONFIGURE OUTPUT "${output}" CONTENT "${body}" @ONLY)
endfunction()
revolvec_code_list("${CMAKE_CURRENT_BINARY_DIR}/builtin_task_codes.cpp" TaskCode "envs/core/task_code.h"
  builtin_task_codes "${task_codes}")
revolvec_code_list("${CMAKE_CURRENT_BINARY_DIR}/builtin_renderer_codes.cpp" RendererCode "envs/render/scene_renderer.h"
  builtin_renderer_codes "${renderer_codes}")

# Debian's MuJoCo 2.2.2 exports /usr/include/libqhull_r/ as an include
# directory, which exists only with libqhull-dev: drop paths that are missing.
find_package(mujoco REQUIRED CONFIG)
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_existing "")
foreach(dir IN LISTS mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing}")

add_library(rv_environments STATIC
  core/env.cpp
  core/trajectory.cpp
  core/aspects.cpp
  task/task_file.cpp
  task/task_programs.cpp
  task/fitness_meter.cpp
  task/training_result.cpp
  baseline_policy.cpp
  mujoco/model.cpp
  mujoco/mujoco_env.cpp
  mujoco/mjcf_sources.cpp
  mujoco/mjcf_env.cpp
  registry.cpp
  ${task_sources}
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_task_files.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/builtin_task_codes.cpp")
target_include_directories(rv_environments PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_environments PUBLIC rv_envs rv_runtime fmt::fmt mujoco::mujoco nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
revolvec_warnings(rv_environments)
# Also linked into the Python extension module.
set_target_properties(rv_environments PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Rendering: MuJoCo offscreen through OSMesa (Mesa's llvmpipe), a task's own
# renderer where it has one (the driving tasks with Cairo), videos through
# Debian's ffmpeg (a child process).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(rv_render STATIC
  render/frame.cpp
  render/mujoco_renderer.cpp
  render/video_writer.cpp
  render/scene_renderer.cpp
  render/trajectory_video.cpp
  ${render_sources}
  "${CMAKE_CURRENT_BINARY_DIR}/builtin_renderer_codes.cpp")
target_link_libraries(rv_render PUBLIC rv_environments PkgConfig::CAIRO PRIVATE PkgConfig::OSMESA)
revolvec_warnings(rv_render)
