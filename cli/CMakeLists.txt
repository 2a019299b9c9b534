# The `revolvec` binary: one executable, one subcommand per task.
# `revolvec import` runs the Python importer, which the binary carries.
revolvec_embed(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_importer.cpp" NAMESPACE rv::cli
  FUNCTION embedded_importer FILES "importer.py=${PROJECT_SOURCE_DIR}/python/revolvec/importer.py")
add_executable(revolvec main.cpp cmd_check.cpp cmd_fmt.cpp cmd_diff.cpp cmd_info.cpp cmd_eval.cpp
  cmd_render.cpp cmd_train.cpp cmd_evolve.cpp cmd_runs.cpp cmd_llm.cpp cmd_feedback.cpp cmd_task.cpp cmd_export.cpp
  cmd_import.cpp cmd_report.cpp "${CMAKE_CURRENT_BINARY_DIR}/embedded_importer.cpp")
target_include_directories(revolvec PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(revolvec PRIVATE rv_compiler rv_envs rv_runtime rv_environments rv_render rv_trainer rv_evolution rv_feedback_server rv_report
  nlohmann_json::nlohmann_json CLI11::CLI11)
revolvec_warnings(revolvec)
