// phasespace_bench's main: the process tuning of phasespace's own main (tune_malloc) first, so
// that the benchmarks measure what the tool does, then Google Benchmark's usual main.
#include <benchmark/benchmark.h>

#include "core/malloc_tuning.h"

int main(int argc, char** argv) {
    phasespace::tune_malloc();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
