urushi_module(json
  SOURCES json_text.cpp
  DEPENDS urushi::image glm::glm nlohmann_json::nlohmann_json)
