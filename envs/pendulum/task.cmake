# pendulum: the simulator (pendulum_env.h) and its balance controller.
list(APPEND task_sources "${dir}/pendulum_env.cpp" "${dir}/pendulum_task.cpp")
list(APPEND task_codes pendulum_task_code)
