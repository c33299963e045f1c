urushi_module(hdr
  SOURCES bracket.cpp response.cpp calibrate.cpp merge.cpp linearise.cpp
  DEPENDS urushi::base urushi::image glm::glm
  PRIVATE_DEPENDS urushi::json nlohmann_json::nlohmann_json)
