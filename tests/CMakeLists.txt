# Tests: doctest unit and golden tests in one binary (run through ctest),
# plus command-line tests of the `revolvec` binary's exit codes and output.
add_executable(rv_tests
  unit/main.cpp
  unit/test_support.cpp
  unit/golden_test.cpp
  unit/parse_test.cpp
  unit/printer_test.cpp
  unit/random_test.cpp
  unit/check_test.cpp
  unit/schema_test.cpp
  unit/diff_test.cpp
  unit/hostile_input_test.cpp
  unit/docs_test.cpp
  unit/runtime_test_support.cpp
  unit/differential_test.cpp
  unit/batch_exp_test.cpp
  unit/paper_rewards_test.cpp
  unit/program_memory_test.cpp
  unit/object_compiler_test.cpp
  unit/runtime_test.cpp
  unit/arrays_test.cpp
  unit/drafts_test.cpp)
target_link_libraries(rv_tests PRIVATE rv_compiler rv_envs rv_runtime nlohmann_json::nlohmann_json doctest::doctest)
target_compile_definitions(rv_tests PRIVATE REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
revolvec_warnings(rv_tests)
# program_memory_test and object_compiler_test include JIT parts that are
# LLVM classes.
find_package(LLVM 16 REQUIRED CONFIG)
target_include_directories(rv_tests SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
target_link_libraries(rv_tests PRIVATE LLVM)

add_test(NAME unit_and_golden COMMAND rv_tests)
add_test(NAME cli COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh" $<TARGET_FILE:revolvec>
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")

# The environments: model facts, layouts, determinism, termination, fitness
# functions, expert rewards, trajectories and rendering (tests/env/).
add_executable(rv_env_tests
  env/main.cpp
  env/core_test.cpp
  env/aspects_test.cpp
  env/fitness_test.cpp
  env/driving_test.cpp
  env/pendulum_test.cpp
  env/humanoid_test.cpp
  env/door_test.cpp
  env/door_opener_test.cpp
  env/trajectory_test.cpp
  env/render_test.cpp
  env/expert_program_test.cpp
  env/task_golden_test.cpp
  env/mjcf_task_test.cpp
  env/training_result_test.cpp)
target_link_libraries(rv_env_tests PRIVATE rv_environments rv_render rv_runtime rv_compiler doctest::doctest)
target_compile_definitions(rv_env_tests PRIVATE REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
revolvec_warnings(rv_env_tests)
add_test(NAME environments COMMAND rv_env_tests)
add_test(NAME env_cli COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/env_cli_test.sh" $<TARGET_FILE:revolvec>
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
add_test(NAME task_example COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/task_example_test.sh" $<TARGET_FILE:revolvec>
         "${CMAKE_CURRENT_BINARY_DIR}/task_example_tmp" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")

# Training: replay, targets, agents, the loop (rl_unit) and four learning
# tests of a minute or two each, separate so that ctest -j runs them side
# by side.
add_executable(rv_rl_tests
  rl/main.cpp
  rl/rl_test_support.cpp
  rl/replay_test.cpp
  rl/targets_test.cpp
  rl/dueling_test.cpp
  rl/agent_test.cpp
  rl/trainer_test.cpp
  rl/warm_start_test.cpp
  rl/learning_test.cpp
  rl/alloc_test.cpp)
target_link_libraries(rv_rl_tests PRIVATE rv_trainer ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json doctest::doctest)
target_include_directories(rv_rl_tests PRIVATE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(rv_rl_tests PRIVATE REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME rl_unit COMMAND rv_rl_tests -tce=learning*)
set_tests_properties(rl_unit PROPERTIES ENVIRONMENT "REVOLVEC_BIN=$<TARGET_FILE:revolvec>")
add_test(NAME rl_learning_sac COMMAND rv_rl_tests "-tc=learning: SAC balances*")
add_test(NAME rl_learning_sac_lr0 COMMAND rv_rl_tests "-tc=learning: SAC with*")
add_test(NAME rl_learning_dqn COMMAND rv_rl_tests "-tc=learning: DQN drives*")
add_test(NAME rl_learning_dqn_lr0 COMMAND rv_rl_tests "-tc=learning: DQN with*")

# The evolution loop (tests/evolution/): configuration, run database,
# sampling, selection, migration, offline operators, the LLM client and
# repair loop against a fake OpenAI-compatible server, feedback modes, and
# whole runs with a fake trainer (kill -9 and resume included).
add_executable(rv_fake_trainer evolution/fake_trainer.cpp)
target_link_libraries(rv_fake_trainer PRIVATE rv_compiler rv_envs rv_environments rv_runtime
  nlohmann_json::nlohmann_json fmt::fmt)
revolvec_warnings(rv_fake_trainer)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(rv_evolution_tests
  evolution/main.cpp
  evolution/support.cpp
  evolution/fake_llm_server.cpp
  evolution/config_test.cpp
  evolution/store_test.cpp
  evolution/algorithm_test.cpp
  evolution/offline_test.cpp
  evolution/llm_client_test.cpp
  evolution/llm_operator_test.cpp
  evolution/llm_run_test.cpp
  evolution/simulated_test.cpp
  evolution/run_test.cpp
  evolution/kill_test.cpp
  evolution/warm_start_test.cpp
  evolution/seeds_test.cpp
  evolution/slurm_test.cpp
  evolution/slurm_executor_test.cpp
  evolution/external_task_test.cpp)
target_link_libraries(rv_evolution_tests PRIVATE rv_evolution PkgConfig::HTTPLIB doctest::doctest)
target_compile_definitions(rv_evolution_tests PRIVATE
  REVOLVEC_BINARY="$<TARGET_FILE:revolvec>" FAKE_TRAINER="$<TARGET_FILE:rv_fake_trainer>"
  REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/evolution_tmp")
add_dependencies(rv_evolution_tests revolvec rv_fake_trainer)
revolvec_warnings(rv_evolution_tests)
add_test(NAME evolution COMMAND rv_evolution_tests)
add_test(NAME study_smoke COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/bench/study_smoke_test.py" "${PROJECT_BINARY_DIR}")
add_test(NAME evolve_cli COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/evolution/evolve_cli_test.sh"
         $<TARGET_FILE:revolvec> $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/evolve_cli_tmp"
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")

# The slurm executor on a private single-node Slurm cluster (tests/slurm/:
# munged, slurmctld and slurmd started under a temporary folder, torn down
# also on failure). Skipped (77) without the Slurm packages or root.
foreach(slurm_case evolve failures timeout resume misconfigured)
  add_test(NAME slurm_${slurm_case}
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh" ${slurm_case} $<TARGET_FILE:revolvec>
                   $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/slurm_${slurm_case}_tmp"
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  # One private cluster at a time: two starting together can draw the same free port.
  set_tests_properties(slurm_${slurm_case} PROPERTIES SKIP_RETURN_CODE 77 LABELS slurm TIMEOUT 900
                       RESOURCE_LOCK slurm_cluster)
endforeach()

# Human feedback (tests/feedback/): Elo and Bradley-Terry, the pair
# schedule and exactly-once storage, the feedback server over HTTP, and a
# whole run in human mode judged through the API by scripted evaluators.
add_executable(rv_feedback_tests
  feedback/main.cpp
  feedback/feedback_support.cpp
  feedback/rating_test.cpp
  feedback/schedule_test.cpp
  feedback/server_test.cpp
  feedback/human_run_test.cpp
  evolution/support.cpp
  evolution/fake_llm_server.cpp)
target_link_libraries(rv_feedback_tests PRIVATE rv_feedback_server rv_evolution PkgConfig::HTTPLIB doctest::doctest)
target_compile_definitions(rv_feedback_tests PRIVATE
  REVOLVEC_BINARY="$<TARGET_FILE:revolvec>" FAKE_TRAINER="$<TARGET_FILE:rv_fake_trainer>"
  REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/feedback_tmp")
add_dependencies(rv_feedback_tests revolvec rv_fake_trainer)
revolvec_warnings(rv_feedback_tests)
add_test(NAME feedback COMMAND rv_feedback_tests)

# The feedback page in Debian's Chromium (tests/browser/: playwright-core
# from npm, installed by scripts/setup.sh; skipped only without chromium).
add_test(NAME feedback_browser COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/browser/browser_test.sh"
         $<TARGET_FILE:revolvec> $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/browser_artifacts")
set_tests_properties(feedback_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME feedback_cli COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/feedback/feedback_cli_test.sh"
         $<TARGET_FILE:revolvec> $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/feedback_cli_tmp"
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")

# `revolvec export` (tests/export/, tests/python/test_export.py): the
# exported numpy, torch and plain-Python functions against the JIT on the
# shipped programs, 1,000 random programs and per-function probes, plus the
# command's exit codes. Needs /usr/bin/python3 with numpy and torch.
add_executable(rv_export_corpus export/export_corpus.cpp)
target_link_libraries(rv_export_corpus PRIVATE rv_compiler rv_envs rv_runtime nlohmann_json::nlohmann_json)
revolvec_warnings(rv_export_corpus)
add_test(NAME python_export COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/python/test_export.py"
         --corpus-tool $<TARGET_FILE:rv_export_corpus> --revolvec $<TARGET_FILE:revolvec>
         --source-dir "${PROJECT_SOURCE_DIR}" --work-dir "${CMAKE_CURRENT_BINARY_DIR}/export_tmp")
set_tests_properties(python_export PROPERTIES TIMEOUT 300)

# `revolvec import` (tests/python/test_import.py): the paper's boxes 13-18 and
# the style set of tests/data/python_rewards imported through the CLI, each
# translation compared with its Python original on random inputs, the
# untranslatable ones failing at their line, and the RV6xxx goldens.
add_test(NAME python_import COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/python/test_import.py"
         --revolvec $<TARGET_FILE:revolvec>)
set_tests_properties(python_import PROPERTIES TIMEOUT 120 ENVIRONMENT "REVOLVEC_PYTHON=/usr/bin/python3")

# The Python package (python/, docs/python.md) under Debian's python3 with
# numpy and torch: the API and its error paths, then the package imported
# from the build tree and from an installed prefix.
add_test(NAME python_package COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/python/test_package.py")
set_tests_properties(python_package PROPERTIES ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REVOLVEC_BIN=$<TARGET_FILE:revolvec>;REVOLVEC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME python_install COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.sh" "${Python3_EXECUTABLE}"
         "${CMAKE_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/python_install_tmp")

# `revolvec report` (tests/report/, evolution/report/): the report model
# read from small fake-trainer runs, its JSON, the lineage graph and each
# kind of bad input; then the page itself in Chromium, and the size of a
# paper-sized run's report.
add_executable(rv_report_tests
  report/main.cpp
  report/report_model_test.cpp
  report/served_report_test.cpp
  evolution/support.cpp)
target_link_libraries(rv_report_tests PRIVATE rv_report rv_feedback_server rv_evolution PkgConfig::HTTPLIB doctest::doctest)
target_include_directories(rv_report_tests PRIVATE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(rv_report_tests PRIVATE
  REVOLVEC_BINARY="$<TARGET_FILE:revolvec>" FAKE_TRAINER="$<TARGET_FILE:rv_fake_trainer>"
  REVOLVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/report_tmp")
add_dependencies(rv_report_tests revolvec rv_fake_trainer)
revolvec_warnings(rv_report_tests)
add_test(NAME report COMMAND rv_report_tests)
add_test(NAME report_browser COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.sh"
         $<TARGET_FILE:revolvec> $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/report_browser_artifacts")
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The report of a 7x16 fake-trainer run without videos stays under 5 MB (the size only; bench/report_size.sh times it).
add_test(NAME report_size COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/report/report_size_test.sh"
         $<TARGET_FILE:revolvec> $<TARGET_FILE:rv_fake_trainer> "${CMAKE_CURRENT_BINARY_DIR}/report_size_artifacts")
set_tests_properties(report_size PROPERTIES TIMEOUT 180)
