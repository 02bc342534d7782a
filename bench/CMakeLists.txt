add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE janssen_dem benchmark::benchmark)
