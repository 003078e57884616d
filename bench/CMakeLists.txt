find_package(benchmark REQUIRED)
# The paper muscle as `myofemd simulate` runs it, for the benchmarks.
add_library(myofem_bench_run STATIC muscle_run.cpp)
target_include_directories(myofem_bench_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_bench_run PUBLIC myofem_core myofem_setup)
target_compile_definitions(myofem_bench_run PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(step_benchmark step_benchmark.cpp)
target_link_libraries(step_benchmark PRIVATE myofem_bench_run myofem_runtime benchmark::benchmark)
# Cost against mesh size (bench/scaling.sh runs the sweep).
add_executable(scaling scaling.cpp)
target_link_libraries(scaling PRIVATE myofem_bench_run myofem_runtime CLI11::CLI11)

add_executable(kernel_benchmark kernel_benchmark.cpp)
target_link_libraries(kernel_benchmark PRIVATE myofem_core myofem_runtime benchmark::benchmark)

# The daemon from outside: end-to-end latency, CPU, memory and deadline misses.
add_library(myofem_bench_daemon STATIC daemon_process.cpp)
target_include_directories(myofem_bench_daemon PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(rt_latency rt_latency.cpp)
target_link_libraries(rt_latency PRIVATE myofem_bench_daemon)
target_link_libraries(rt_latency PRIVATE myofem_client myofem_formats)
target_compile_definitions(rt_latency PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MYOFEMD_PATH="$<TARGET_FILE:myofemd>")
add_dependencies(rt_latency myofemd)

# myofem-record under a lab's load: loss counted by sequence numbers.
add_executable(record_load record_load.cpp)
target_link_libraries(record_load PRIVATE myofem_client myofem_recording)
target_compile_definitions(record_load PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MYOFEM_RECORD_PATH="$<TARGET_FILE:myofem-record>")
add_dependencies(record_load myofem-record)

# One myofemd under EMG and muscle load, and its memory over a soak.
add_executable(daemon_load daemon_load.cpp)
target_link_libraries(daemon_load PRIVATE myofem_client myofem_bench_daemon)
target_compile_definitions(daemon_load PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MYOFEMD_PATH="$<TARGET_FILE:myofemd>")
add_dependencies(daemon_load myofemd)

# A limb's step: two paper muscles on one hinge, on one thread or one muscle per core.
add_executable(limb_benchmark limb_benchmark.cpp)
target_link_libraries(limb_benchmark PRIVATE myofem_setup myofem_synthetic_emg myofem_runtime
  benchmark::benchmark)
target_compile_definitions(limb_benchmark PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
