urushi_test(json
  SOURCES json_reader_test.cpp
  DEPENDS urushi::json)
