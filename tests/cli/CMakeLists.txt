urushi_test(cli
  SOURCES cli_test.cpp
  DEPENDS urushi::image)
target_compile_definitions(test_cli PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_cli urushi)

# `urushi trace` and `urushi fidelity` (issue 7).
urushi_test(trace_cli
  SOURCES trace_cli_test.cpp
  DEPENDS urushi::image nlohmann_json::nlohmann_json)
target_compile_definitions(test_trace_cli PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_trace_cli urushi)

# `urushi nashiji`, its coat files and its stereo pictures (issue 8).
urushi_test(nashiji_cli
  SOURCES nashiji_cli_test.cpp
  DEPENDS urushi::image)
target_compile_definitions(test_nashiji_cli PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_nashiji_cli urushi)

# FIFOs and device nodes through every path flag, multi-file outputs written whole or not at all, and messages
# that name the real problem (issue 20).
urushi_test(files_cli
  SOURCES files_cli_test.cpp messages_cli_test.cpp readers_test.cpp
  DEPENDS urushi::geometry urushi::image)
target_compile_definitions(test_files_cli PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_files_cli urushi)
