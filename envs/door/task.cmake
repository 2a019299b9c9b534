# door: the simulator (door_env.h).
list(APPEND task_sources "${dir}/door_env.cpp" "${dir}/door_task.cpp")
list(APPEND task_codes door_task_code)
