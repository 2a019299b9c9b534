# Benchmarks: programs that print tables (bench/run.sh); never timed tests.
add_executable(bench_frontend bench_frontend.cpp)
target_link_libraries(bench_frontend PRIVATE rv_compiler rv_envs)

add_executable(bench_relabel bench_relabel.cpp)
target_link_libraries(bench_relabel PRIVATE rv_environments rv_runtime)
revolvec_warnings(bench_relabel)

add_executable(bench_reward bench_reward.cpp handwritten_rewards.cpp handwritten_batch.cpp mvec_floor.cpp)
target_link_libraries(bench_reward PRIVATE rv_compiler rv_envs rv_environments rv_runtime nlohmann_json::nlohmann_json)
target_include_directories(bench_reward PRIVATE "${PROJECT_SOURCE_DIR}")
# The hand-written baseline is compiled as a careful engineer would: -O2, no fast-math.
set_source_files_properties(handwritten_rewards.cpp PROPERTIES COMPILE_OPTIONS "-O2;-ffp-contract=off")
set_source_files_properties(handwritten_batch.cpp PROPERTIES COMPILE_OPTIONS "-O2;-ffp-contract=off")
set_source_files_properties(mvec_floor.cpp PROPERTIES COMPILE_OPTIONS "-O2;-mavx2;-mfma")
target_link_libraries(bench_reward PRIVATE mvec)
# The batched hand-written box 13 a second time, built by clang 16, whose
# code generator is the JIT's (LLVM 16): g++ and clang make code of
# different speed from the same intrinsics, and the JIT is compared with
# the faster of the two. clang-16 is installed by scripts/setup.sh (for
# fuzzing); without it the bench shows g++'s build only.
find_program(REVOLVEC_CLANGXX clang++-16)
if(REVOLVEC_CLANGXX)
  set(clang_hand "${CMAKE_CURRENT_BINARY_DIR}/handwritten_batch_clang.o")
  add_custom_command(OUTPUT "${clang_hand}"
    COMMAND "${REVOLVEC_CLANGXX}" -std=c++20 -O2 -ffp-contract=off -fPIE "-I${PROJECT_SOURCE_DIR}"
            -Dbox13_avx512_batch=box13_avx512_batch_clang
            -c "${CMAKE_CURRENT_SOURCE_DIR}/handwritten_batch.cpp" -o "${clang_hand}"
    DEPENDS handwritten_batch.cpp handwritten_batch.h "${PROJECT_SOURCE_DIR}/runtime/jit/batch_exp.h"
    COMMENT "hand-written box 13 batch, clang 16" VERBATIM)
  target_sources(bench_reward PRIVATE "${clang_hand}")
  target_compile_definitions(bench_reward PRIVATE REVOLVEC_CLANG_HAND=1)
endif()

add_executable(bench_envs bench_envs.cpp)
target_link_libraries(bench_envs PRIVATE rv_environments rv_render)

add_executable(bench_rl bench_rl.cpp)
target_link_libraries(bench_rl PRIVATE rv_trainer rv_rl rv_compiler rv_envs fmt::fmt nlohmann_json::nlohmann_json "${TORCH_LIBRARIES}")
target_include_directories(bench_rl PRIVATE "${PROJECT_SOURCE_DIR}")
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE rv_compiler rv_envs rv_runtime)
target_include_directories(bench_pipeline PRIVATE "${PROJECT_SOURCE_DIR}")
# It asks the code generator (an LLVM module) whether a program's step code has loops.
find_package(LLVM 16 REQUIRED CONFIG)
target_include_directories(bench_pipeline SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
target_link_libraries(bench_pipeline PRIVATE LLVM)
