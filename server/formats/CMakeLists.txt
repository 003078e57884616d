# File formats: the readers and writers of meshes (Gmsh, TetGen, VTK), EMG (CSV, EDF/BDF/GDF),
# motion (CSV, OpenSim .sto/.mot) and fibers (CSV, VTK). They know the mesh's types and Eigen
# only: no model is built here (that is server/setup's), so a client that reads a recording
# links nothing of the simulation.
add_library(myofem_formats
  file_limits.cpp
  gmsh_mesh.cpp
  tetgen_mesh.cpp
  vtu_mesh.cpp
  vtk_writer.cpp
  emg_recording.cpp
  biosig_header.cpp
  biosig_records.cpp
  edf_writer.cpp
  motion_recording.cpp
  fiber_file.cpp
  fiber_vtk_writer.cpp)
target_include_directories(myofem_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(myofem_formats PUBLIC myofem_mesh)
# A record's samples become physical values as libbiosig computes them, each product and sum
# rounded on its own: with x86-64-v3's fused multiply-adds the offset of a symmetric range
# (-1000.1..1000.1 uV) came out 2e-14 instead of 0, and the samples no longer libbiosig's.
set_source_files_properties(biosig_records.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Synthetic EMG (labelled as such in the file): the formats' recording, shaped by the EMG
# stage's filter design.
add_library(myofem_synthetic_emg synthetic_emg.cpp)
target_link_libraries(myofem_synthetic_emg PUBLIC myofem_formats myofem_emg)
