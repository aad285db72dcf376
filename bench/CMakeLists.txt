find_package(benchmark REQUIRED)
add_executable(gammarl_bench bench_envs.cpp)
target_compile_options(gammarl_bench PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_bench PRIVATE gammarl_core benchmark::benchmark benchmark::benchmark_main)
