# The programs: `urushi` (command-line tool) and `urushi-kiosk` (the kiosk). What both share — reading a
# command line, failing with one line — is urushi::common; library code both need lives in core/.
add_library(urushi_common STATIC common/args.cpp common/budgets.cpp common/exceptions.cpp common/kiosk_settings.cpp)
add_library(urushi::common ALIAS urushi_common)
target_include_directories(urushi_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_common PUBLIC urushi::base urushi::interaction glm::glm PRIVATE urushi::options)

add_library(urushi_cli STATIC urushi/brdf_command.cpp urushi/render_options.cpp urushi/spheremap_command.cpp
            urushi/hdr_command.cpp urushi/makie_command.cpp urushi/progress.cpp urushi/capture_command.cpp
            urushi/exhibit_view.cpp urushi/trace_command.cpp urushi/fidelity.cpp urushi/fidelity_command.cpp
            urushi/nashiji_command.cpp)
add_library(urushi::cli ALIAS urushi_cli)
target_include_directories(urushi_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_cli PUBLIC urushi::core urushi::capture urushi::common
                           PRIVATE urushi::options nlohmann_json::nlohmann_json)

add_executable(urushi urushi/main.cpp)
target_link_libraries(urushi PRIVATE urushi::cli urushi::options)

# The kiosk a museum installs (docs/kiosk.md).
add_executable(urushi-kiosk kiosk/main.cpp kiosk/options.cpp kiosk/frame_loop.cpp kiosk/exhibit_stage.cpp
               kiosk/nashiji_stage.cpp kiosk/overlays.cpp kiosk/benchmark.cpp kiosk/soak.cpp)
target_link_libraries(urushi-kiosk PRIVATE urushi::core urushi::common urushi::platform urushi::options)
