# File readers and writers, outside the pure core.
add_library(myofem_io
  gmsh_mesh.cpp
  tetgen_mesh.cpp
  vtk_writer.cpp
  emg_recording.cpp
  motion_recording.cpp
  biosig_header.cpp
  biosig_records.cpp
  file_limits.cpp
  edf_writer.cpp
  synthetic_emg.cpp
  simulation_config.cpp
  muscle_spec.cpp
  muscle_loader.cpp
  fiber_file.cpp
  fiber_vtk_writer.cpp
  vtu_mesh.cpp
  daemon_config.cpp)
target_include_directories(myofem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(myofem_io PUBLIC myofem_mesh)
# A record's samples become physical values as libbiosig computes them, each product and sum
# rounded on its own: with x86-64-v3's fused multiply-adds the offset of a symmetric range
# (-1000.1..1000.1 uV) came out 2e-14 instead of 0, and the samples no longer libbiosig's.
set_source_files_properties(biosig_records.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

find_package(yaml-cpp REQUIRED)
# msgs/names.hpp: the topic-name rule, header-only (no DDS link).
target_include_directories(myofem_io PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_io PUBLIC myofem_core PRIVATE yaml-cpp)
