add_executable(myofemd
  main.cpp
  mesh_command.cpp
  contract_command.cpp
  simulate_command.cpp
  synth_emg_command.cpp
  paper_command.cpp)
target_link_libraries(myofemd PRIVATE myofem_core myofem_io CLI11::CLI11)
