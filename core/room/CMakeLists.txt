urushi_module(room
  SOURCES environment_map.cpp builtin_rooms.cpp median_cut.cpp
  DEPENDS urushi::base urushi::image glm::glm)
