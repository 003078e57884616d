# Programs that talk to myofemd over DDS, through msgs/ only.
add_library(myofem_client STATIC common/client_options.cpp)
target_include_directories(myofem_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_client PUBLIC myofem_msgs myofem_common CLI11::CLI11)
target_compile_definitions(myofem_client PRIVATE
  MYOFEM_DEFAULT_DDS_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")


add_executable(myofem-monitor monitor/monitor_main.cpp)
target_link_libraries(myofem-monitor PRIVATE myofem_client)
add_executable(myofem-command command/command_main.cpp)
target_link_libraries(myofem-command PRIVATE myofem_client)

# Recordings: SQLite.
find_package(SQLite3 REQUIRED)
# One reader and one writer own the schema, its column order and the version check.
add_library(myofem_recording STATIC common/sqlite_db.cpp common/recording_reader.cpp)
target_include_directories(myofem_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_recording PUBLIC SQLite::SQLite3)

# The writer takes the wire's types; the readers (export, replay) need no DDS.
add_library(myofem_recording_writer STATIC common/recording_writer.cpp)
target_link_libraries(myofem_recording_writer PUBLIC myofem_recording myofem_msgs)

add_executable(myofem-record record/record_main.cpp)
target_link_libraries(myofem-record PRIVATE myofem_client myofem_recording_writer)
add_executable(myofem-export export/export_main.cpp)
# The surfaces' .vtu/.pvd writer is server/formats' (the project's one VTK writer).
target_link_libraries(myofem-export PRIVATE myofem_recording myofem_formats myofem_common CLI11::CLI11)
add_executable(myofem-replay replay/replay_main.cpp)
target_link_libraries(myofem-replay PRIVATE myofem_client myofem_formats myofem_recording)
add_executable(myofem-synth synth/synth_main.cpp)
target_link_libraries(myofem-synth PRIVATE myofem_client myofem_synthetic_emg)

# The biofeedback dashboard: a libwebsockets bridge serving dashboard/web.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)
add_library(myofem_dashboard STATIC dashboard/hub.cpp dashboard/json_text.cpp
                                    dashboard/dds_feed.cpp dashboard/ws_server.cpp
                                    dashboard/admission.cpp)
target_include_directories(myofem_dashboard PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(myofem_dashboard PUBLIC myofem_client PRIVATE PkgConfig::LWS)
add_executable(myofem-dashboard dashboard/dashboard_main.cpp)
target_link_libraries(myofem-dashboard PRIVATE myofem_dashboard)
target_compile_definitions(myofem-dashboard PRIVATE
  MYOFEM_DASHBOARD_WEB="${CMAKE_CURRENT_SOURCE_DIR}/dashboard/web")
