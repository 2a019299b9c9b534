# Reinforcement learning: SAC and clipped double DQN in LibTorch (CPU), the
# replay buffers, acting through Eigen, and the training loop. LibTorch is
# included only by sac.cpp and dqn.cpp (through torch_nets.h).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(rv_rl_core STATIC replay_buffer.cpp sum_tree.cpp prioritized_replay.cpp eigen_mlp.cpp
  dueling_net.cpp transition_log.cpp)
target_include_directories(rv_rl_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_rl_core PUBLIC Eigen3::Eigen)
# Eigen's kernels for the host CPU; Eigen types never cross a header.
set_source_files_properties(eigen_mlp.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
# GCC 12 reports false (maybe-)uninitialized warnings inside Eigen's AVX-512 kernels.
set_source_files_properties(dueling_net.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-Wno-maybe-uninitialized;-Wno-uninitialized")
revolvec_warnings(rv_rl_core)

add_library(rv_rl STATIC sac.cpp dqn.cpp)
target_link_libraries(rv_rl PUBLIC rv_rl_core PRIVATE ${TORCH_LIBRARIES})

# The training loop: no LibTorch headers, only the agents' interfaces.
add_library(rv_trainer STATIC agent.cpp train_config.cpp trainer.cpp relabel.cpp warm_start.cpp)
target_link_libraries(rv_trainer PUBLIC rv_rl rv_runtime rv_environments
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
revolvec_warnings(rv_trainer)
