find_package(benchmark REQUIRED)
add_executable(gammarl_bench bench_envs.cpp)
target_compile_options(gammarl_bench PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_bench PRIVATE gammarl_core benchmark::benchmark benchmark::benchmark_main)

# Learner benchmarks link LibTorch, in a binary of their own.
add_executable(gammarl_bench_learners bench_ppo.cpp bench_sac.cpp bench_controllers.cpp gemm_floor.cpp)
target_compile_options(gammarl_bench_learners PRIVATE ${GAMMARL_WARNINGS})
target_compile_definitions(gammarl_bench_learners PRIVATE GAMMARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(gammarl_bench_learners PRIVATE gammarl_nn benchmark::benchmark benchmark::benchmark_main)
