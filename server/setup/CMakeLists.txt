# Set-up: from a user's YAML to what the core runs. The run and daemon configs (yaml-cpp, every
# key checked and named), the muscle's spec and its loader (mesh files through server/formats,
# attachments, fibers traced or read, MVC calibration with the EMG chain).
find_package(yaml-cpp REQUIRED)
add_library(myofem_setup
  simulation_config.cpp
  muscle_spec.cpp
  muscle_loader.cpp
  daemon_config.cpp
  limb_config.cpp)
target_include_directories(myofem_setup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# msgs/names.hpp: the topic-name rule, header-only (no DDS link).
target_include_directories(myofem_setup PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_setup PUBLIC myofem_formats myofem_core PRIVATE yaml-cpp)
