urushi_module(exhibit
  SOURCES builtin.cpp exhibit.cpp image_header.cpp load.cpp parse.cpp
  DEPENDS urushi::base urushi::image urushi::geometry urushi::brdf glm::glm
  PRIVATE_DEPENDS urushi::json nlohmann_json::nlohmann_json)
