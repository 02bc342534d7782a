add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE janssen_dem benchmark::benchmark)
add_executable(bench_digest bench_digest.cpp)
target_link_libraries(bench_digest PRIVATE janssen_dem GSL::gsl)
