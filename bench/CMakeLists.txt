# Benchmarks: programs that print tables (bench/run.sh); never timed tests.
add_executable(bench_frontend bench_frontend.cpp)
target_link_libraries(bench_frontend PRIVATE rv_compiler rv_envs)

add_executable(bench_envs bench_envs.cpp)
target_link_libraries(bench_envs PRIVATE rv_environments rv_render)
