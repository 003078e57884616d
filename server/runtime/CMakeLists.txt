# The host's side of the core's threading: threads that run a step's parallel parts and the
# solvers' work off the step (RefreshWorker), and the doorbell that wakes them. Hosts
# (the daemon, the offline runner, benchmarks) link it; the core does not.
find_package(Threads REQUIRED)
add_library(myofem_runtime step_threads.cpp refresh_worker.cpp)
target_include_directories(myofem_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(myofem_runtime PUBLIC myofem_fem Threads::Threads)
