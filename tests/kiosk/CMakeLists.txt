urushi_test(kiosk
  SOURCES kiosk_test.cpp kiosk_files_test.cpp
  DEPENDS urushi::interaction urushi::image)
target_compile_definitions(test_kiosk PRIVATE URUSHI_KIOSK_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi-kiosk>")
add_dependencies(test_kiosk urushi-kiosk)
