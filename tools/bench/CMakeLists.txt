# Google Benchmark programs (Release builds): one file per module.
add_executable(bench_fastmarch bench_fastmarch.cpp)
target_link_libraries(bench_fastmarch PRIVATE riemesh::fastmarch benchmark::benchmark riemesh::warnings)
add_executable(bench_image bench_image.cpp)
target_link_libraries(bench_image PRIVATE riemesh::imaging benchmark::benchmark riemesh::warnings)
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE riemesh::refine benchmark::benchmark riemesh::warnings)
add_executable(bench_sampling bench_sampling.cpp)
target_link_libraries(bench_sampling PRIVATE riemesh::refine benchmark::benchmark riemesh::warnings)
