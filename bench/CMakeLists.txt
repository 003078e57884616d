find_package(benchmark REQUIRED)
add_executable(step_benchmark step_benchmark.cpp)
target_link_libraries(step_benchmark PRIVATE myofem_core benchmark::benchmark)
add_executable(kernel_benchmark kernel_benchmark.cpp)
target_link_libraries(kernel_benchmark PRIVATE myofem_core benchmark::benchmark)

# The daemon from outside: end-to-end latency, CPU, memory and deadline misses.
add_executable(rt_latency rt_latency.cpp)
target_link_libraries(rt_latency PRIVATE myofem_client myofem_io)
target_compile_definitions(rt_latency PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MYOFEMD_PATH="$<TARGET_FILE:myofemd>")
add_dependencies(rt_latency myofemd)
