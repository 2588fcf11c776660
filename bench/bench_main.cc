// legd-bench's main: the heap tuned as legd tunes it (base/heap_tuning.h),
// so the figures are the daemon's.

#include <benchmark/benchmark.h>

#include "base/heap_tuning.h"

int main(int argc, char** argv) {
  legd::KeepFreedHeapMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
