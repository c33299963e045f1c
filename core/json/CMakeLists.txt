urushi_module(json
  SOURCES json_reader.cpp json_text.cpp
  DEPENDS urushi::base urushi::image glm::glm nlohmann_json::nlohmann_json)
