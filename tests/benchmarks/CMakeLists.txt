# phasespace_bench: Google Benchmark executable (run by hand, never by ctest).
