# driving: the simulator (driving_env.h with its road maps, traffic and the
# route-following driver) and its own renderer (driving_renderer.h, Cairo).
list(APPEND task_sources "${dir}/road_map.cpp" "${dir}/traffic.cpp" "${dir}/driving_env.cpp"
     "${dir}/scripted_driver.cpp" "${dir}/driving_task.cpp")
list(APPEND render_sources "${dir}/driving_renderer.cpp")
list(APPEND task_codes driving_task_code)
list(APPEND renderer_codes driving_renderer_code)
