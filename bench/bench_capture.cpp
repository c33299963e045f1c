// Placeholder: the capture conversions benchmark.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
