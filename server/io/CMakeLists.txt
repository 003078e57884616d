# File readers and writers, outside the pure core.
add_library(myofem_io
  gmsh_mesh.cpp
  tetgen_mesh.cpp
  vtk_writer.cpp)
target_include_directories(myofem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(myofem_io PUBLIC myofem_mesh)
