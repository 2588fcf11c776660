#include "base/heap_tuning.h"

#include <malloc.h>

namespace legd {

void KeepFreedHeapMemory() {
  // Blocks below the largest mmap threshold glibc allows (32 MB on 64-bit,
  // 512 KB on 32-bit) come from the heap rather than their own mmap, which
  // is unmapped on free; the heap is trimmed only beyond 256 MB free at its
  // top. Fixed values also turn off glibc's adjustment of both from what is
  // freed, so the mmap threshold is set first: if that failed, trimming is
  // left as it was (a fixed trim threshold alone would pin the mmap one at
  // its 128 KB default).
  constexpr int kMmapMax = sizeof(long) >= 8 ? 32 << 20 : 512 << 10;
  if (mallopt(M_MMAP_THRESHOLD, kMmapMax) == 1) mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace legd
