# The evolution loop (issue 6): run database (SQLite), configuration,
# executors, the island-model algorithm, offline and LLM operators, feedback
# modes. Prompts from prompts/ are compiled into the library.
find_package(SQLite3 REQUIRED)
find_package(CURL REQUIRED)

set(prompt_files "")
foreach(p system init mutation_auto mutation_human crossover_auto crossover_human repair)
  list(APPEND prompt_files "${p}=${PROJECT_SOURCE_DIR}/prompts/${p}.md")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_prompts.cpp"
  NAMESPACE rv::evo FUNCTION embedded_prompts FILES ${prompt_files})

add_library(rv_evolution STATIC
  store/sqlite.cpp
  store/run_db.cpp
  run/config.cpp
  run/run_dir.cpp
  run/evolution_loop.cpp
  run/live_view.cpp
  execute/executor.cpp
  execute/local_executor.cpp
  execute/subprocess.cpp
  execute/slurm_state.cpp
  execute/slurm_script.cpp
  execute/slurm_probe.cpp
  execute/slurm_executor.cpp
  execute/training_result.cpp
  algorithm/sampling.cpp
  algorithm/population.cpp
  operators/tree_edit.cpp
  operators/gp_mutation.cpp
  operators/gp_crossover.cpp
  operators/offline_operator.cpp
  feedback/stats_text.cpp
  feedback/elo.cpp
  feedback/human_feedback.cpp
  feedback/feedback_provider.cpp
  llm/chat_client.cpp
  llm/prompt_library.cpp
  llm/reply_program.cpp
  llm/llm_operator.cpp
  operators/make_operator.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_prompts.cpp")
target_include_directories(rv_evolution PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_evolution
  PUBLIC rv_compiler rv_envs rv_environments SQLite::SQLite3 nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE rv_render tomlplusplus::tomlplusplus CURL::libcurl)
revolvec_warnings(rv_evolution)
