# The wire contract: IDL compiled by Cyclone's idlc into C types, and the RAII layer over the
# Cyclone DDS C API. Nothing else in myofem calls dds_*.
idlc_generate(TARGET myofem_msg_types
  FILES
    idl/EmgFrame.idl idl/EmgStreamInfo.idl idl/MuscleInfo.idl idl/MuscleState.idl
    idl/SurfaceTopology.idl idl/SurfaceFrame.idl idl/ServerStatus.idl idl/Command.idl
  WARNINGS no-implicit-extensibility)

add_library(myofem_msgs STATIC dds.cpp topics.cpp)
# The generated C sources are the idlc target's interface sources: linked PRIVATE so they compile
# once, into this library, and not again into every program that uses it.
target_include_directories(myofem_msgs PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(myofem_msgs PRIVATE myofem_msg_types PUBLIC CycloneDDS::ddsc)

# Acquisition examples (docs/acquisition.md): a lab's loop publishing EmgFrame_s, in C on the
# raw Cyclone API and in C++ on this layer.
add_executable(myofem_emg_publisher_c examples/emg_publisher.c)
target_link_libraries(myofem_emg_publisher_c PRIVATE myofem_msg_types CycloneDDS::ddsc m)
set_target_properties(myofem_emg_publisher_c PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)
add_executable(myofem_emg_publisher_cpp examples/emg_publisher.cpp)
target_link_libraries(myofem_emg_publisher_cpp PRIVATE myofem_msgs)
set_target_properties(myofem_emg_publisher_cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)
