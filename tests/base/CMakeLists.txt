urushi_test(base
  SOURCES atomic_file_test.cpp base_test.cpp line_reader_test.cpp quote_test.cpp read_file_test.cpp
  DEPENDS urushi::base)
