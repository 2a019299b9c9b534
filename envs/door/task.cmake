# door: the simulator (door_env.h) and its scripted opener (door_opener.h).
list(APPEND task_sources "${dir}/door_env.cpp" "${dir}/door_task.cpp" "${dir}/door_opener.cpp")
list(APPEND task_codes door_task_code)
