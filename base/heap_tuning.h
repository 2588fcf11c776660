#pragma once

namespace legd {

// Keeps memory the process frees for reuse instead of handing it back to
// the kernel at once. Each scan allocates and frees blocks of 50-200 KB
// (points, obstacle lists, messages); with glibc's defaults the heap's top
// is trimmed after each free above 128 KB and every next scan page-faults it
// back in, spending more time in the kernel than computing. Resident memory
// then stays at its peak, which a daemon of steady load reaches in seconds.
// Call once, early in main.
void KeepFreedHeapMemory();

}  // namespace legd
