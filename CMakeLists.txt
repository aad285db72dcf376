cmake_minimum_required(VERSION 3.25)
project(gammarl VERSION 0.1.0 LANGUAGES CXX)

# Release by default: RL code is useless in Debug on 2 cores.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are also linked into the Python extension (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GAMMARL_BUILD_TESTS "Build the unit tests" ON)
option(GAMMARL_BUILD_BENCHMARKS "Build the benchmarks" ON)
# Data-parallel PPO over MPI (mpirun -np R gammarl train ...; docs/cluster.md). Without MPI
# gammarl builds and runs the same, in one process per run.
option(GAMMARL_BUILD_PYTHON "Build the Python package when pybind11 is found" ON)
option(GAMMARL_WITH_MPI "Build data-parallel training over MPI when MPI is found" ON)

include(cmake/CheckBlas.cmake)
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)  # play --export (trajectories), sweep --status --json
# Debian's mujoco CMake package names /usr/include/libqhull_r, which it does not install:
# link the library directly (its headers are in /usr/include/mujoco).
find_library(GAMMARL_MUJOCO_LIBRARY mujoco REQUIRED)
find_library(GAMMARL_XXHASH_LIBRARY xxhash REQUIRED)  # checkpoint checksums (core/files)
find_package(Torch REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# gammarl export --format onnx writes ONNX's protobuf messages and runs its checker (docs/export.md)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)

set(GAMMARL_WARNINGS -Wall -Wextra -Wpedantic)

# --- gammarl_core: environments and their machinery (no LibTorch, so it builds fast) ---
# `git describe` of the tree, refreshed at every build (rewritten only when it changes).
set(GAMMARL_GIT_DESCRIBE_CPP ${CMAKE_BINARY_DIR}/generated/git_describe.cpp)
add_custom_target(gammarl_git_describe
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${GAMMARL_GIT_DESCRIBE_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitDescribe.cmake
  BYPRODUCTS ${GAMMARL_GIT_DESCRIBE_CPP}
  COMMENT "git describe")

add_library(gammarl_core STATIC
  gammarl/core/space.cpp
  gammarl/core/env.cpp
  gammarl/core/goal.cpp
  gammarl/core/files.cpp
  gammarl/core/options.cpp
  gammarl/core/registry.cpp
  gammarl/core/plugin.cpp
  gammarl/core/image.cpp
  gammarl/core/thread_pool.cpp
  gammarl/core/stop_signal.cpp
  gammarl/core/vector_env.cpp
  gammarl/core/env_checker.cpp
  gammarl/dist/collective.cpp
  gammarl/envs/builtin.cpp
  gammarl/envs/tetris/pieces.cpp
  gammarl/envs/tetris/board.cpp
  gammarl/envs/tetris/rules.cpp
  gammarl/envs/tetris/game.cpp
  gammarl/envs/tetris/tetris_env.cpp
  gammarl/envs/tetris/heuristic.cpp
  gammarl/envs/tetris/render.cpp
  gammarl/envs/tetris/recording.cpp
  gammarl/envs/classic/cartpole.cpp
  gammarl/envs/chain/chain.cpp
  gammarl/envs/classic/pendulum.cpp
  gammarl/core/fields.cpp
  gammarl/nn/network_config.cpp
  gammarl/nn/gaussian.cpp
  gammarl/algos/ppo/config.cpp
  gammarl/algos/sac/config.cpp
  gammarl/discount/controllers.cpp
  gammarl/discount/progressive.cpp
  gammarl/discount/adaptive.cpp
  gammarl/discount/bandit.cpp
  gammarl/discount/meta_gradient.cpp
  gammarl/discount/population.cpp
  gammarl/algos/ppo/gae.cpp
  gammarl/algos/ppo/meta_gradient.cpp
  gammarl/algos/ppo/normalization.cpp
  gammarl/algos/sac/replay_buffer.cpp
  gammarl/algos/sac/her.cpp
  gammarl/algos/sac/targets.cpp
  gammarl/envs/manipulator/arm_model.cpp
  gammarl/envs/manipulator/default_arm.cpp
  gammarl/envs/manipulator/reach_env.cpp
  gammarl/envs/manipulator/render.cpp
  gammarl/core/build_info.cpp
  ${GAMMARL_GIT_DESCRIBE_CPP}
)
add_dependencies(gammarl_core gammarl_git_describe)
# build_info names what the numbers depend on; LibTorch's version is the one found here, so
# that reporting it does not load LibTorch (gammarl --version starts in milliseconds).
set_source_files_properties(gammarl/core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "GAMMARL_VERSION=\"${PROJECT_VERSION}\";GAMMARL_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";GAMMARL_LIBTORCH_VERSION=\"${Torch_VERSION}\"")
target_include_directories(gammarl_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(gammarl_core PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_core PUBLIC fmt::fmt Threads::Threads ${CMAKE_DL_LIBS} PRIVATE tomlplusplus::tomlplusplus ${GAMMARL_MUJOCO_LIBRARY} ${GAMMARL_XXHASH_LIBRARY})

if(GAMMARL_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_sources(gammarl_core PRIVATE gammarl/dist/mpi_collective.cpp)
  target_compile_definitions(gammarl_core PRIVATE GAMMARL_WITH_MPI)
  target_link_libraries(gammarl_core PRIVATE MPI::MPI_CXX)
  message(STATUS "gammarl: data-parallel training over MPI (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "gammarl: no MPI: each run trains in one process")
endif()
set(GAMMARL_HAVE_MPI ${MPI_CXX_FOUND})


# --- gammarl_base: the learners' LibTorch-free half: SAC and its dense networks, the trainer,
# sweeps, reports, export. A SAC run never loads LibTorch (train/torch_backend.hpp). ---
add_library(gammarl_base STATIC
  gammarl/nn/runtime.cpp
  gammarl/nn/kernels.cpp
  gammarl/nn/dense.cpp
  gammarl/algos/sac/sac.cpp
  gammarl/algos/sac/meta_gradient.cpp
  gammarl/algos/sac/soft_q_probe.cpp
  gammarl/algos/sac/twin_q.cpp
  gammarl/train/run_config.cpp
  gammarl/train/csv_log.cpp
  gammarl/train/run_logs.cpp
  gammarl/train/progress.cpp
  gammarl/train/run_folder.cpp
  gammarl/train/summary.cpp
  gammarl/train/checkpoint.cpp
  gammarl/train/learner.cpp
  gammarl/train/torch_backend_loader.cpp
  gammarl/train/trainer.cpp
  gammarl/train/run_lock.cpp
  gammarl/train/ranks.cpp
  gammarl/train/resources.cpp
  gammarl/train/policy.cpp
  gammarl/experiments/sweep_spec.cpp
  gammarl/experiments/sweep.cpp
  gammarl/experiments/process.cpp
  gammarl/experiments/pbt.cpp
  gammarl/experiments/sweep_files.cpp
  gammarl/experiments/sweep_status.cpp
  gammarl/experiments/slurm.cpp
  gammarl/experiments/aggregate.cpp
  gammarl/experiments/report.cpp
  gammarl/experiments/report_table.cpp
  gammarl/experiments/report_across_tasks.cpp
  gammarl/experiments/landscape.cpp
  gammarl/experiments/report_runs.cpp
  gammarl/experiments/compare_runs.cpp
  gammarl/export/policy_graph.cpp
  gammarl/export/header_export.cpp
  gammarl/export/onnx_export.cpp
)
target_include_directories(gammarl_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(gammarl_base PRIVATE ${GAMMARL_WARNINGS})
# nn/kernels calls cblas_sgemm directly: link the BLAS interface LibTorch itself uses.
find_library(GAMMARL_BLAS_LIBRARY NAMES libblas.so.3 blas REQUIRED)
target_link_libraries(gammarl_base PUBLIC gammarl_core
                      PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                              ${CMAKE_DL_LIBS} ${GAMMARL_BLAS_LIBRARY} Eigen3::Eigen onnx)

# --- the LibTorch half: PPO (its networks, losses, checkpoints) and what reads PPO's
# checkpoints, compiled once with one precompiled header. As objects, so that both gammarl_nn
# and the command line's libgammarl_torch.so take them. ---
add_library(gammarl_torch_objects OBJECT
  gammarl/nn/blas.cpp
  gammarl/nn/actor_critic.cpp
  gammarl/nn/categorical.cpp
  gammarl/nn/conv.cpp
  gammarl/nn/fast_torso.cpp
  gammarl/nn/bound_parameters.cpp
  gammarl/algos/ppo/loss_grad.cpp
  gammarl/algos/ppo/fast_actor_critic.cpp
  gammarl/algos/ppo/data_parallel.cpp
  gammarl/algos/ppo/ppo.cpp
  gammarl/algos/ppo/value_probe.cpp
  gammarl/algos/ppo/rollout_advantages.cpp
  gammarl/train/ppo_learner.cpp
  gammarl/train/torch_backend.cpp
  gammarl/export/ppo_policy_graph.cpp
)
target_include_directories(gammarl_torch_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(gammarl_torch_objects PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_torch_objects PRIVATE fmt::fmt ${TORCH_LIBRARIES}
                      tomlplusplus::tomlplusplus Eigen3::Eigen)
target_precompile_headers(gammarl_torch_objects PRIVATE gammarl/nn/torch_pch.hpp)

# --- gammarl_nn: everything, LibTorch half built in (tests, benchmarks, Python, users) ---
add_library(gammarl_nn STATIC $<TARGET_OBJECTS:gammarl_torch_objects>)
target_link_libraries(gammarl_nn PUBLIC gammarl_base gammarl_core ${TORCH_LIBRARIES})
# The base finds the LibTorch half through a weak symbol, which would not take its object
# from this archive by itself.
target_link_options(gammarl_nn INTERFACE "LINKER:--undefined=gammarl_torch_backend")

# --- the command-line program ---
# The command line is a library that a small executable loads (cli/launcher.cpp): the
# executable catches Ctrl-C and SIGTERM from its first instruction, through the half second
# that LibTorch takes to load. --help, --version and `envs` come from a second library
# without LibTorch (cli/lite_main.cpp), which starts in milliseconds. All three land in the
# build folder, side by side.
add_library(gammarl_cli_common OBJECT gammarl/cli/app.cpp gammarl/cli/cmd_envs.cpp)
target_compile_options(gammarl_cli_common PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_cli_common PRIVATE gammarl_core CLI11::CLI11)
set_target_properties(gammarl_cli_common PROPERTIES CXX_VISIBILITY_PRESET hidden)

# SHARED, not MODULE: libgammarl_torch.so links against it, to use its one copy of the base
# and the core (all their objects, so that every symbol the LibTorch half needs is there; the
# archives that gammarl_base brings then add nothing).
add_library(gammarl_cli SHARED
  $<TARGET_OBJECTS:gammarl_core>
  $<TARGET_OBJECTS:gammarl_base>
  gammarl/cli/main.cpp
  gammarl/cli/cmd_play.cpp
  gammarl/cli/cmd_train.cpp
  gammarl/cli/cmd_eval.cpp
  gammarl/cli/cmd_sweep.cpp
  gammarl/cli/cmd_pbt.cpp
  gammarl/cli/cmd_report.cpp
  gammarl/cli/cmd_export.cpp
)
set_target_properties(gammarl_cli PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
target_compile_options(gammarl_cli PRIVATE ${GAMMARL_WARNINGS})
target_compile_definitions(gammarl_cli PRIVATE GAMMARL_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(gammarl_cli PRIVATE gammarl_cli_common gammarl_base gammarl_core
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

# The LibTorch half for the command line, loaded when a command first needs PPO.
add_library(gammarl_torch MODULE $<TARGET_OBJECTS:gammarl_torch_objects>)
set_target_properties(gammarl_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN")
target_link_libraries(gammarl_torch PRIVATE gammarl_cli ${TORCH_LIBRARIES} fmt::fmt)

add_library(gammarl_cli_lite MODULE gammarl/cli/lite_main.cpp)
set_target_properties(gammarl_cli_lite PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
target_compile_options(gammarl_cli_lite PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_cli_lite PRIVATE gammarl_cli_common gammarl_core CLI11::CLI11)

add_executable(gammarl gammarl/cli/launcher.cpp)
target_compile_options(gammarl PRIVATE ${GAMMARL_WARNINGS})
target_include_directories(gammarl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gammarl PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(gammarl gammarl_cli gammarl_cli_lite gammarl_torch)

include(cmake/Install.cmake)

if(GAMMARL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(GAMMARL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAMMARL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
