# The environments. rv_envs holds only the schemas (the front end and the
# fuzzer need nothing else); rv_environments holds the simulators, the
# registry, fitness functions and trajectories; rv_render draws them.
set(env_names driving humanoid door loop pendulum)
set(schema_files "")
set(expert_files "")
set(aspect_files "")
foreach(env ${env_names})
  list(APPEND schema_files "${env}=${CMAKE_CURRENT_SOURCE_DIR}/${env}/schema.toml")
  list(APPEND expert_files "${env}=${CMAKE_CURRENT_SOURCE_DIR}/${env}/expert.rv")
  list(APPEND aspect_files "${env}=${CMAKE_CURRENT_SOURCE_DIR}/${env}/aspects.rv")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp"
  NAMESPACE rv::envs FUNCTION embedded_schemas FILES ${schema_files})

add_library(rv_envs STATIC schemas.cpp "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp")
target_link_libraries(rv_envs PUBLIC rv_compiler)
revolvec_warnings(rv_envs)

if(REVOLVEC_FUZZ)
  return()
endif()

revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_experts.cpp"
  NAMESPACE rv::envs FUNCTION embedded_experts FILES ${expert_files})
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_aspects.cpp"
  NAMESPACE rv::envs FUNCTION embedded_aspects FILES ${aspect_files})
set(model_files "")
foreach(env humanoid door pendulum)
  list(APPEND model_files "${env}=${CMAKE_CURRENT_SOURCE_DIR}/${env}/${env}.xml")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp"
  NAMESPACE rv::envs FUNCTION embedded_models FILES ${model_files})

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
  core/fitness.cpp
  core/trajectory.cpp
  core/baseline_policy.cpp
  core/aspects.cpp
  driving/road_map.cpp
  driving/traffic.cpp
  driving/driving_env.cpp
  driving/scripted_driver.cpp
  mujoco/model.cpp
  mujoco/mujoco_env.cpp
  pendulum/pendulum_env.cpp
  humanoid/humanoid_env.cpp
  door/door_env.cpp
  registry.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_experts.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_aspects.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp")
target_include_directories(rv_environments PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_environments PUBLIC rv_envs fmt::fmt mujoco::mujoco
  PRIVATE nlohmann_json::nlohmann_json)
revolvec_warnings(rv_environments)

# Rendering: MuJoCo offscreen through OSMesa (Mesa's llvmpipe), the driving
# tasks with Cairo, videos through Debian's ffmpeg (a child process).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(rv_render STATIC
  render/frame.cpp
  render/mujoco_renderer.cpp
  render/driving_renderer.cpp
  render/video_writer.cpp
  render/trajectory_video.cpp)
target_link_libraries(rv_render PUBLIC rv_environments PkgConfig::CAIRO PRIVATE PkgConfig::OSMESA)
revolvec_warnings(rv_render)
