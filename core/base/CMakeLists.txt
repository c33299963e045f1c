urushi_module(base
  SOURCES atomic_file.cpp thread_pool.cpp
  DEPENDS Threads::Threads)
