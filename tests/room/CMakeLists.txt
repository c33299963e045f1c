urushi_test(room
  SOURCES room_test.cpp room_render_test.cpp
  DEPENDS urushi::room urushi::render urushi::exhibit urushi::image)
