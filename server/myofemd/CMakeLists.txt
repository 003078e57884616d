# The daemon's pieces that tests drive directly: frame checking, queues, step timing.
add_library(myofemd_service STATIC
  emg_frame_check.cpp
  frame_intake.cpp
  command_check.cpp
  realtime.cpp
  step_timing.cpp
  motion_feed.cpp
  reception.cpp
  step_loop.cpp
  state_publisher.cpp
  step_target.cpp
  host.cpp)
target_include_directories(myofemd_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(myofemd_service PUBLIC myofem_core myofem_runtime myofem_setup myofem_synthetic_emg myofem_msgs spdlog::spdlog)

add_executable(myofemd
  main.cpp
  mesh_command.cpp
  contract_command.cpp
  simulate_command.cpp
  limb_simulate.cpp
  motion_file.cpp
  emg_mvc.cpp
  fibers_command.cpp
  synth_emg_command.cpp
  paper_command.cpp
  run_command.cpp)
target_link_libraries(myofemd PRIVATE myofemd_service myofem_common CLI11::CLI11)
target_compile_definitions(myofemd PRIVATE MYOFEM_VERSION="${PROJECT_VERSION}")
