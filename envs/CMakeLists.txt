# Environment data compiled into the binary: the schema of every
# environment (more of each environment arrives with the environments).
set(schema_files "")
foreach(env driving humanoid door)
  list(APPEND schema_files "${env}=${CMAKE_CURRENT_SOURCE_DIR}/${env}/schema.toml")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp"
  NAMESPACE rv::envs FUNCTION embedded_schemas FILES ${schema_files})

add_library(rv_envs STATIC schemas.cpp "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp")
target_link_libraries(rv_envs PUBLIC rv_compiler)
revolvec_warnings(rv_envs)
