# The programs: `urushi` (command-line tool). The kiosk program arrives with its issue.
add_library(urushi_cli STATIC urushi/args.cpp urushi/brdf_command.cpp urushi/render_job.cpp urushi/spheremap_command.cpp
            urushi/hdr_command.cpp urushi/makie_command.cpp urushi/progress.cpp)
add_library(urushi::cli ALIAS urushi_cli)
target_include_directories(urushi_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_cli PUBLIC urushi::core PRIVATE urushi::options)

add_executable(urushi urushi/main.cpp)
target_link_libraries(urushi PRIVATE urushi::cli urushi::options)
