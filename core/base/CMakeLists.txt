urushi_module(base
  SOURCES atomic_file.cpp quote.cpp read_file.cpp simd_targets.cpp thread_pool.cpp
  DEPENDS Threads::Threads
  PRIVATE_DEPENDS hwy::hwy)
