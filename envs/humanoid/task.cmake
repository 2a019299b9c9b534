# humanoid: the simulator (humanoid_env.h).
list(APPEND task_sources "${dir}/humanoid_env.cpp" "${dir}/humanoid_task.cpp")
list(APPEND task_codes humanoid_task_code)
