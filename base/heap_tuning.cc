#include "base/heap_tuning.h"

#include <malloc.h>

namespace legd {

void KeepFreedHeapMemory() {
  // Trim only beyond 256 MB free at the top; blocks below 32 MB come from
  // the heap rather than their own mmap (which is unmapped on free). Fixed
  // values also turn off glibc's adjustment of both from what is freed.
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum
}

}  // namespace legd
