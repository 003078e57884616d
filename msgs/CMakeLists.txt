# The wire contract: IDL compiled by Cyclone's idlc into C types, and the RAII layer over the
# Cyclone DDS C API. Nothing else in myofem calls dds_*. Installed (component "msgs") as two
# libraries with a CMake package (find_package(myofem_msgs): myofem::msgs_c, myofem::msgs) and
# pkg-config files, so a lab's acquisition code builds against the contract without this tree.
idlc_generate(TARGET myofem_msg_types
  FILES
    idl/EmgFrame.idl idl/EmgStreamInfo.idl idl/MuscleInfo.idl idl/MuscleState.idl
    idl/SurfaceTopology.idl idl/SurfaceFrame.idl idl/ServerStatus.idl idl/Command.idl
    idl/MotionFrame.idl idl/JointState.idl
  WARNINGS no-implicit-extensibility)

include(GNUInstallDirs)
set(MYOFEM_MSGS_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/myofem)

# The generated C types (the idlc target's interface sources), compiled once, here. C programs
# link this one alone.
get_target_property(msg_type_files myofem_msg_types INTERFACE_SOURCES)
set(msg_type_headers ${msg_type_files})
list(FILTER msg_type_headers INCLUDE REGEX "\\.h$")
add_library(myofem_msgs_c STATIC ${msg_type_files})
target_include_directories(myofem_msgs_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}> $<INSTALL_INTERFACE:${MYOFEM_MSGS_INCLUDE_DIR}>)
target_link_libraries(myofem_msgs_c PUBLIC CycloneDDS::ddsc)
set_target_properties(myofem_msgs_c PROPERTIES EXPORT_NAME msgs_c POSITION_INDEPENDENT_CODE ON)

# The C++ layer: RAII participant, readers and writers, the QoS profiles, the topic names.
add_library(myofem_msgs STATIC dds.cpp topics.cpp)
target_include_directories(myofem_msgs PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${MYOFEM_MSGS_INCLUDE_DIR}>)
target_link_libraries(myofem_msgs PUBLIC myofem_msgs_c)
target_compile_features(myofem_msgs PUBLIC cxx_std_20)
set_target_properties(myofem_msgs PROPERTIES EXPORT_NAME msgs POSITION_INDEPENDENT_CODE ON)

# Acquisition examples (docs/acquisition.md): a lab's loop publishing EmgFrame_s, in C on the
# raw Cyclone API and in C++ on this layer. tests/msgs builds them again against the installed
# package.
add_executable(myofem_emg_publisher_c examples/emg_publisher.c)
target_link_libraries(myofem_emg_publisher_c PRIVATE myofem_msgs_c m)
set_target_properties(myofem_emg_publisher_c PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)
add_executable(myofem_emg_publisher_cpp examples/emg_publisher.cpp)
target_link_libraries(myofem_emg_publisher_cpp PRIVATE myofem_msgs)
set_target_properties(myofem_emg_publisher_cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)

# Installation: headers under include/myofem (msgs/*.hpp and the generated *.h), the IDL and
# the examples under share/myofem, the package config and the pkg-config files.
install(TARGETS myofem_msgs_c myofem_msgs EXPORT myofem_msgs_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT msgs)
install(FILES dds.hpp topics.hpp names.hpp DESTINATION ${MYOFEM_MSGS_INCLUDE_DIR}/msgs
        COMPONENT msgs)
install(FILES ${msg_type_headers} DESTINATION ${MYOFEM_MSGS_INCLUDE_DIR} COMPONENT msgs)
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/myofem/idl COMPONENT msgs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/myofem/examples COMPONENT msgs)
install(EXPORT myofem_msgs_targets NAMESPACE myofem:: FILE myofem_msgs_targets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/myofem_msgs COMPONENT msgs)
include(CMakePackageConfigHelpers)
configure_package_config_file(myofem_msgsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/myofem_msgsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/myofem_msgs)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/myofem_msgsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/myofem_msgsConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/myofem_msgsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/myofem_msgs COMPONENT msgs)
# The pkg-config files find the prefix from their own place, so an installed tree can move.
file(RELATIVE_PATH pc_to_prefix ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
foreach(pc myofem_msgs myofem_msgs_c)
  configure_file(${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT msgs)
endforeach()
