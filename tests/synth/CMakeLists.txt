urushi_test(synth
  SOURCES synth_test.cpp
  DEPENDS urushi::synth urushi::image nlohmann_json::nlohmann_json)
