# The programs: `urushi` (command-line tool) and `urushi-kiosk` (the kiosk).
add_library(urushi_cli STATIC urushi/args.cpp urushi/brdf_command.cpp urushi/render_job.cpp urushi/spheremap_command.cpp
            urushi/hdr_command.cpp urushi/makie_command.cpp urushi/progress.cpp urushi/capture_command.cpp
            urushi/exhibit_view.cpp urushi/trace_command.cpp urushi/fidelity.cpp urushi/fidelity_command.cpp
            urushi/nashiji_command.cpp)
add_library(urushi::cli ALIAS urushi_cli)
target_include_directories(urushi_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_cli PUBLIC urushi::core urushi::capture urushi_kiosk_scene
                           PRIVATE urushi::options nlohmann_json::nlohmann_json)

add_executable(urushi urushi/main.cpp)
target_link_libraries(urushi PRIVATE urushi::cli urushi::options)

# The kiosk a museum installs (docs/kiosk.md).
add_library(urushi_kiosk_scene STATIC kiosk/kiosk_scene.cpp kiosk/nashiji_stage.cpp)
target_include_directories(urushi_kiosk_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_kiosk_scene PUBLIC urushi::core PRIVATE urushi::options)
add_executable(urushi-kiosk kiosk/main.cpp)
target_link_libraries(urushi-kiosk PRIVATE urushi_kiosk_scene urushi::cli urushi::platform urushi::options)
