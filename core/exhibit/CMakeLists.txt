urushi_module(exhibit
  SOURCES placeholder.cpp
  DEPENDS urushi::base urushi::image urushi::geometry urushi::brdf glm::glm
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
