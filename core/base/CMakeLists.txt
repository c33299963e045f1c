urushi_module(base
  SOURCES atomic_file.cpp read_file.cpp thread_pool.cpp
  DEPENDS Threads::Threads)
