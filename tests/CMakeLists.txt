find_package(GTest REQUIRED)
include(GoogleTest)

add_library(myofem_test_support STATIC support/box_mesh.cpp support/temp_dir.cpp)
target_include_directories(myofem_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(myofem_test_support PUBLIC myofem_core GTest::gtest GTest::gtest_main)

# One test executable per stage keeps link times down on two cores.
function(myofem_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE myofem_test_support myofem_setup myofem_synthetic_emg)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MYOFEM_BIN=$<TARGET_FILE:myofemd>")
endfunction()

myofem_test(mesh_tests
  core/mesh/fusiform_muscle_test.cpp
  core/mesh/tet_mesh_test.cpp
  core/mesh/mesh_quality_test.cpp)
myofem_test(emg_tests
  core/emg/filter_design_test.cpp
  core/emg/emg_excitation_test.cpp
  core/activation/activation_test.cpp)
myofem_test(fiber_tests
  core/fiber/hill_curves_test.cpp
  core/fiber/embedded_fibers_test.cpp
  core/fiber/hill_muscle_tendon_test.cpp
  core/fiber/fiber_field_test.cpp
  core/sim/muscle_simulator_test.cpp
  core/sim/muscle_driver_test.cpp
  core/sim/motion_track_test.cpp)
myofem_test(fem_tests
  core/fem/material_test.cpp
  core/fem/corotational_element_test.cpp
  core/fem/element_rotation_test.cpp
  core/fem/batched_element_pass_test.cpp
  core/fem/bar_test.cpp
  core/fem/nodal_volume_term_test.cpp
  core/fem/incompressible_solid_test.cpp
  core/fem/implicit_euler_test.cpp
  core/fem/linear_solver_test.cpp
  core/fem/two_level_test.cpp
  core/fem/two_thread_step_test.cpp
  runtime/step_threads_test.cpp
  runtime/refresh_worker_test.cpp)
target_link_libraries(fem_tests PRIVATE myofem_runtime)
myofem_test(io_tests
  formats/gmsh_mesh_test.cpp
  formats/tetgen_mesh_test.cpp
  formats/emg_recording_test.cpp
  formats/motion_recording_test.cpp
  formats/biosig_header_test.cpp
  formats/biosig_records_test.cpp
  formats/file_limits_test.cpp
  setup/simulation_config_test.cpp
  setup/muscle_loader_test.cpp
  formats/vtu_mesh_test.cpp
  myofemd/myofemd_cli_test.cpp
  setup/config_reference_test.cpp)
target_compile_definitions(io_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# libbiosig cross-checks the project's EDF/GDF reader (its pkg-config file carries malformed -D
# flags: found by hand).
find_path(BIOSIG_INCLUDE_DIR biosig.h REQUIRED)
find_library(BIOSIG_LIBRARY biosig REQUIRED)
target_include_directories(io_tests PRIVATE ${BIOSIG_INCLUDE_DIR})
target_link_libraries(io_tests PRIVATE ${BIOSIG_LIBRARY})
# The golden states were made by the Release build with the default -march: other builds
# (sanitizers, other optimisation or FMA use) round differently and do not build that test.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT MYOFEM_SANITIZE AND MYOFEM_ARCH STREQUAL "x86-64-v3")
  target_compile_definitions(io_tests PRIVATE MYOFEM_GOLDEN_BUILD=1)
endif()
add_dependencies(io_tests myofemd)

# Lint: the core stays pure, and the tree is clang-formatted.
add_test(NAME lint.core_is_pure
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/core_is_pure.sh ${PROJECT_SOURCE_DIR}/server/core)
add_test(NAME lint.fem_parts_layered
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/fem_parts_layered.sh ${PROJECT_SOURCE_DIR}/server/core/fem)
add_test(NAME lint.formats_know_meshes_only
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/formats_know_meshes_only.sh
    ${PROJECT_SOURCE_DIR}/server/formats)
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME lint.clang_format
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_format.sh ${CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
endif()

# The allocation guard interposes malloc: its own executable.
add_executable(allocation_tests core/fem/step_allocation_test.cpp support/malloc_counter.cpp)
target_link_libraries(allocation_tests PRIVATE myofem_test_support myofem_runtime)
gtest_discover_tests(allocation_tests DISCOVERY_TIMEOUT 60)

myofem_test(validation_tests validation/paper_figures_test.cpp validation/moving_muscle_test.cpp)
# A limb: hinges and the muscles' loads on them.
myofem_test(limb_tests core/limb/joint_load_test.cpp core/limb/limb_driver_test.cpp
  core/sim/free_tendon_test.cpp
  core/limb/joint_dynamics_test.cpp)
target_compile_definitions(limb_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(limb_tests PRIVATE myofem_runtime)
target_compile_definitions(validation_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The daemon's parts, driven directly.
myofem_test(daemon_unit_tests
  myofemd/emg_frame_check_test.cpp
  myofemd/frame_intake_test.cpp
  myofemd/command_check_test.cpp
  myofemd/spsc_queue_test.cpp
  myofemd/step_timing_test.cpp
  myofemd/motion_feed_test.cpp
  setup/daemon_config_test.cpp
  formats/synthetic_emg_test.cpp)
target_link_libraries(daemon_unit_tests PRIVATE myofemd_service)
target_compile_definitions(daemon_unit_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# myofemd as a process and its peers over loopback DDS. Serial: each runs the paper muscle
# in real time, and two at once would not fit two cores.
add_executable(integration_tests integration/daemon_peer.cpp integration/daemon_test.cpp
  integration/limb_daemon_test.cpp
  integration/clients_test.cpp)
target_link_libraries(integration_tests PRIVATE myofem_msgs GTest::gtest GTest::gtest_main)
target_include_directories(integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(integration_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MYOFEM_BIN_PATH="$<TARGET_FILE:myofemd>" MYOFEM_REPLAY_PATH="$<TARGET_FILE:myofem-replay>"
  MYOFEM_RECORD_PATH="$<TARGET_FILE:myofem-record>" MYOFEM_EXPORT_PATH="$<TARGET_FILE:myofem-export>"
  MYOFEM_MONITOR_PATH="$<TARGET_FILE:myofem-monitor>" MYOFEM_COMMAND_PATH="$<TARGET_FILE:myofem-command>"
  MYOFEM_SYNTH_PATH="$<TARGET_FILE:myofem-synth>"
  MYOFEM_EXAMPLE_C="$<TARGET_FILE:myofem_emg_publisher_c>"
  MYOFEM_EXAMPLE_CPP="$<TARGET_FILE:myofem_emg_publisher_cpp>")
add_dependencies(integration_tests myofemd myofem-replay myofem-record myofem-export myofem-monitor
  myofem-command
  myofem-synth
  myofem_emg_publisher_c myofem_emg_publisher_cpp)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60
  PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS integration)

# The dashboard bridge's parts, and the page in a real browser (Debian's chromium through
# playwright-core) against a daemon fed by replay.
# The recording library (clients/common): its writer and its reader.
add_executable(recording_tests clients/recording_test.cpp)
target_link_libraries(recording_tests PRIVATE myofem_recording_writer myofem_test_support)
gtest_discover_tests(recording_tests DISCOVERY_TIMEOUT 60)

add_executable(dashboard_tests dashboard/hub_test.cpp dashboard/dds_feed_test.cpp
  dashboard/admission_test.cpp)
target_link_libraries(dashboard_tests PRIVATE myofem_dashboard GTest::gtest GTest::gtest_main)
target_compile_definitions(dashboard_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dashboard_tests DISCOVERY_TIMEOUT 60)
find_program(NODE node)
if(NODE)
  add_test(NAME dashboard_browser
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/dashboard_test.mjs
            ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/test-artifacts)
  add_test(NAME dashboard_band COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/band_test.mjs)
  # A hosted limb's joint panel, against myofemd hosting config/myofemd-limb.yaml.
  add_test(NAME dashboard_limb_browser
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/limb_test.mjs
            ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/test-artifacts)
  set_tests_properties(dashboard_limb_browser PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
    LABELS "integration;browser"
    ENVIRONMENT "MYOFEM_DAEMON=$<TARGET_FILE:myofemd>;MYOFEM_REPLAY=$<TARGET_FILE:myofem-replay>;MYOFEM_DASHBOARD=$<TARGET_FILE:myofem-dashboard>")
  set_tests_properties(dashboard_browser PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
    LABELS "integration;browser"
    ENVIRONMENT "MYOFEM_DAEMON=$<TARGET_FILE:myofemd>;MYOFEM_REPLAY=$<TARGET_FILE:myofem-replay>;MYOFEM_DASHBOARD=$<TARGET_FILE:myofem-dashboard>;MYOFEM_RECORD=$<TARGET_FILE:myofem-record>;MYOFEM_MONITOR=$<TARGET_FILE:myofem-monitor>")
else()
  message(WARNING "node not found: the dashboard's browser test is not registered")
endif()

# The threaded tests alone, for the ThreadSanitizer build (.ci/run): the worker pool, the
# refresh worker, the two-thread step, the queues, the frame intake and a limb's muscles on two
# threads (.ci/run picks that test of its file), without the rest of their suites' heavy
# translation units. The daemon's own threads run under TSan in tests/tsan/daemon_smoke.sh.
if(MYOFEM_SANITIZE MATCHES "thread")
  myofem_test(threaded_tests
    runtime/step_threads_test.cpp
    runtime/refresh_worker_test.cpp
    core/fem/two_thread_step_test.cpp
    myofemd/spsc_queue_test.cpp
    myofemd/frame_intake_test.cpp
    core/limb/limb_driver_test.cpp)
  target_link_libraries(threaded_tests PRIVATE myofem_runtime myofemd_service)
  target_compile_definitions(threaded_tests PRIVATE MYOFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# DDS Security with a PKI made by scripts/make-lab-pki and real processes (openssl, Release
# clients). Serial: it runs the paper muscle in real time.
add_test(NAME security.lab_pki
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security/lab_pki_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(security.lab_pki PROPERTIES RUN_SERIAL TRUE TIMEOUT 180
  ENVIRONMENT "MYOFEM_TEST_DOMAIN=74")

# Faults: a network cut between two network namespaces (root; skipped without). Serial: it runs
# the paper muscle in real time.
add_test(NAME faults.network_cut
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/network_cut_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(faults.network_cut PROPERTIES RUN_SERIAL TRUE TIMEOUT 120
  SKIP_RETURN_CODE 77 ENVIRONMENT "MYOFEM_TEST_DOMAIN=77")

add_subdirectory(fuzz)

# The docs are true (tests/docs): every command line in README.md and docs/ against its
# program's --help, every relative link; the man pages installed and whole. The configuration
# reference is checked against the readers in io_tests (ConfigReference).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# The README's own-recording example as written: live (daemon, replay, recorder) against
# offline, state for state (64 s of real EMG replayed in real time).
add_test(NAME docs.readme_recording
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_recording_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(docs.readme_recording PROPERTIES TIMEOUT 400
  ENVIRONMENT "MYOFEM_TEST_DOMAIN=84")
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_test(NAME man_pages
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/man_pages_test.sh ${PROJECT_BINARY_DIR})
endif()

# A lab network: the daemon and the acquisition on two hosts (network namespaces) with the
# shipped lab DDS configs, unicast and multicast (root; skipped without). Serial: it runs the
# paper muscle in real time.
add_test(NAME network.lab
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/network/lab_network_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(network.lab PROPERTIES RUN_SERIAL TRUE TIMEOUT 120
  SKIP_RETURN_CODE 77 ENVIRONMENT "MYOFEM_TEST_DOMAIN=78")

# Acquisition code builds against the installed contract (find_package(myofem_msgs) and
# pkg-config), and what it publishes reaches a recorder.
add_test(NAME msgs.installed_contract
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/msgs/installed_contract_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(msgs.installed_contract PROPERTIES TIMEOUT 180
  ENVIRONMENT "MYOFEM_TEST_DOMAIN=79")

# The release tests (label "release": .ci/run runs them after the README's test command, which
# leaves them out; together about 17 minutes on two cores, 14 of them the image's build).
# The Debian package: built by cpack, installed by apt into a fresh Debian 12 root
# (debootstrap), run there, removed and purged (root and the Debian archive; skipped without
# root). Serial: it runs the paper muscle in real time.
add_test(NAME package.deb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES RUN_SERIAL TRUE TIMEOUT 900 LABELS release
  SKIP_RETURN_CODE 77 ENVIRONMENT "MYOFEM_TEST_DOMAIN=80")

# The container image: docker/Dockerfile built by podman on a base image made from the Debian
# archive, then the daemon, a replay and a recorder in three containers (root; skipped
# without). Serial: its build takes both cores, and the paper muscle runs in real time.
add_test(NAME docker.image COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docker/image_test.sh)
set_tests_properties(docker.image PROPERTIES RUN_SERIAL TRUE TIMEOUT 2400 LABELS release
  SKIP_RETURN_CODE 77 ENVIRONMENT "MYOFEM_TEST_DOMAIN=81")
