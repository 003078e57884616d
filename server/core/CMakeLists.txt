# The pure simulation core: one library per pipeline stage, each depending only on earlier
# stages; myofem_core aggregates them. Links Eigen, CHOLMOD and the standard library only.

add_library(myofem_mesh
  mesh/tet_mesh.cpp
  mesh/surface_extraction.cpp
  mesh/fusiform_muscle.cpp
  mesh/labelled_mesh.cpp
  mesh/mesh_quality.cpp
  mesh/node_selection.cpp
  mesh/tet_locator.cpp)
target_include_directories(myofem_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(myofem_mesh PUBLIC Eigen3::Eigen)

add_library(myofem_fem
  fem/element/material.cpp
  fem/element/element_rotation.cpp
  fem/element/corotational_element.cpp
  fem/sparse/block_sparse_matrix.cpp
  fem/model/fem_model.cpp
  fem/model/nodal_volume_term.cpp
  fem/parallel/parallel_tasks.cpp
  fem/parallel/element_partition.cpp
  fem/assembly/batched_element_pass.cpp
  fem/assembly/element_assembly.cpp
  fem/sparse/two_way_ordering.cpp
  fem/sparse/cholmod_factor.cpp
  fem/sparse/recycling_allocator.cpp
  fem/sparse/supernodal_solve.cpp
  fem/solve/rigid_body_aggregation.cpp
  fem/solve/two_level_cycle.cpp
  fem/solve/cholmod_solver.cpp
  fem/solve/deferred_factor.cpp
  fem/solve/pcg_solver.cpp
  fem/solve/linear_solver.cpp
  fem/integrate/implicit_euler.cpp
  fem/integrate/static_solver.cpp)
target_link_libraries(myofem_fem PUBLIC myofem_mesh PRIVATE SuiteSparse::CHOLMOD)
# The float solve's reductions are vectorised through OpenMP simd pragmas (no OpenMP runtime).
set_source_files_properties(fem/sparse/supernodal_solve.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")

add_library(myofem_core INTERFACE)
target_link_libraries(myofem_core INTERFACE myofem_mesh myofem_fem)


add_library(myofem_emg
  emg/sos_filter.cpp
  emg/filter_design.cpp
  emg/emg_excitation.cpp)
target_include_directories(myofem_emg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_library(myofem_activation
  activation/neural_activation.cpp
  activation/first_order_activation.cpp)
target_include_directories(myofem_activation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(myofem_core INTERFACE myofem_emg myofem_activation)

add_library(myofem_fiber
  fiber/hill_curves.cpp
  fiber/embedded_fibers.cpp
  fiber/hill_muscle_tendon.cpp
  fiber/fiber_field.cpp
  fiber/cross_section_seeds.cpp
  fiber/fiber_tracer.cpp)
target_link_libraries(myofem_fiber PUBLIC myofem_fem PRIVATE SuiteSparse::CHOLMOD)
target_link_libraries(myofem_core INTERFACE myofem_fiber)

add_library(myofem_outputs outputs/surface_strain.cpp)
target_link_libraries(myofem_outputs PUBLIC myofem_fiber)
target_link_libraries(myofem_core INTERFACE myofem_outputs)

add_library(myofem_sim
  sim/muscle_definition.cpp
  sim/paper_muscle.cpp
  sim/free_tendon.cpp
  sim/muscle_simulator.cpp
  sim/muscle_driver.cpp
  sim/motion_track.cpp
  sim/paper_experiments.cpp
  sim/force_velocity_ramps.cpp)
target_link_libraries(myofem_sim PUBLIC myofem_fem myofem_fiber myofem_activation myofem_emg)
target_link_libraries(myofem_core INTERFACE myofem_sim)

# A limb: hinges between bodies, and the muscles' loads on them (torques, moment arms).
add_library(myofem_limb limb/hinge.cpp limb/joint_load.cpp limb/limb_definition.cpp
  limb/limb_driver.cpp limb/joint_dynamics.cpp)
target_link_libraries(myofem_limb PUBLIC myofem_sim)
target_link_libraries(myofem_core INTERFACE myofem_limb)
