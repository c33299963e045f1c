// Placeholder: the makie benchmark arrives with core/makie.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
