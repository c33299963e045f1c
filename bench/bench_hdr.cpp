// Placeholder: the hdr benchmark arrives with core/hdr.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
