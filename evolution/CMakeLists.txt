# The evolution loop (issue 6): run database (SQLite), configuration,
# executors, the island-model algorithm, offline and LLM operators, feedback
# modes. Prompts from prompts/ are compiled into the library.
find_package(SQLite3 REQUIRED)
find_package(CURL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(prompt_files "")
foreach(p system init mutation_auto mutation_human crossover_auto crossover_human reflection_auto reflection_human
         repair feedback_human)
  list(APPEND prompt_files "${p}=${PROJECT_SOURCE_DIR}/prompts/${p}.md")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_prompts.cpp"
  NAMESPACE rv::evo FUNCTION embedded_prompts FILES ${prompt_files})

add_library(rv_evolution STATIC
  store/sqlite.cpp
  store/run_db.cpp
  store/run_db_evaluations.cpp
  store/run_summary.cpp
  run/config.cpp
  run/run_dir.cpp
  run/evolution_loop.cpp
  run/loop_evaluations.cpp
  run/loop_warm_start.cpp
  run/live_view.cpp
  execute/executor.cpp
  execute/local_executor.cpp
  execute/subprocess.cpp
  execute/slurm_state.cpp
  execute/slurm_script.cpp
  execute/slurm_probe.cpp
  execute/slurm_executor.cpp
  algorithm/sampling.cpp
  algorithm/interval.cpp
  algorithm/population.cpp
  operators/program_index.cpp
  operators/tree_edit.cpp
  operators/gp_mutation.cpp
  operators/gp_crossover.cpp
  operators/offline_operator.cpp
  feedback/stats_text.cpp
  feedback/elo.cpp
  feedback/bradley_terry.cpp
  feedback/feedback_text.cpp
  feedback/evaluators.cpp
  feedback/pair_schedule.cpp
  feedback/human_feedback.cpp
  feedback/feedback_provider.cpp
  llm/server_error.cpp
  llm/request_shape.cpp
  llm/chat_client.cpp
  llm/llm_ledger.cpp
  llm/llm_ping.cpp
  llm/prompt_library.cpp
  llm/reply_program.cpp
  llm/llm_operator.cpp
  operators/make_operator.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_prompts.cpp")
target_include_directories(rv_evolution PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_evolution
  PUBLIC rv_compiler rv_envs rv_environments SQLite::SQLite3 nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE rv_render tomlplusplus::tomlplusplus CURL::libcurl Eigen3::Eigen)
revolvec_warnings(rv_evolution)

# The feedback server (issue 7): cpp-httplib routes, the API, and the pages
# of evolution/feedback/web/ compiled into the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(web_files "")
foreach(f judge.html admin.html style.css judge.js admin.js)
  list(APPEND web_files "${f}=${CMAKE_CURRENT_SOURCE_DIR}/feedback/web/${f}")
endforeach()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp"
  NAMESPACE rv::evo FUNCTION embedded_web FILES ${web_files})
add_library(rv_feedback_server STATIC
  feedback/feedback_api.cpp
  feedback/feedback_admin.cpp
  feedback/feedback_server.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp")
target_link_libraries(rv_feedback_server PUBLIC rv_evolution PRIVATE PkgConfig::HTTPLIB rv_report)
revolvec_warnings(rv_feedback_server)

# `revolvec report` (issue 21): the report model, the lineage through
# Graphviz, and the page of evolution/report/web/ with uPlot (npm, pinned in
# evolution/report/web/package-lock.json, installed by scripts/setup.sh)
# compiled into the library, so the written file needs nothing else.
set(report_web "${CMAKE_CURRENT_SOURCE_DIR}/report/web")
set(uplot_dist "${report_web}/node_modules/uplot/dist")
if(NOT EXISTS "${uplot_dist}/uPlot.iife.min.js")
  message(FATAL_ERROR "uPlot is missing from ${report_web}/node_modules: run scripts/setup.sh")
endif()
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_report_web.cpp"
  NAMESPACE rv::evo FUNCTION embedded_report_web FILES
  "report.html=${report_web}/report.html" "report.css=${report_web}/report.css" "report.js=${report_web}/report.js"
  "compare.html=${report_web}/compare.html" "compare.js=${report_web}/compare.js"
  "uPlot.iife.min.js=${uplot_dist}/uPlot.iife.min.js" "uPlot.min.css=${uplot_dist}/uPlot.min.css")
add_library(rv_report STATIC
  report/individual_files.cpp
  report/report_model.cpp
  report/report_json.cpp
  report/compare_model.cpp
  report/lineage_graph.cpp
  report/report_page.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_report_web.cpp")
target_link_libraries(rv_report PUBLIC rv_evolution)
revolvec_warnings(rv_report)
