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
