#pragma once
/// @file
/// glibc heap settings for crashreel's work: large buffers allocated and freed over and over
/// (llvmpipe's per-frame buffers, a reader's file bytes). Called first thing by crashreel's main
/// and by the benchmarks, so that they measure what crashreel does.

#include <malloc.h>

namespace crashreel {

inline void ConfigureHeap() {
  // llvmpipe allocates and frees large buffers every frame; glibc would hand them back to the
  // kernel and fault them in again (measured 21 -> 83 fps at 720p, rendering-notes.md). A
  // 4 KiB page fault costs about 12 us on the development machines.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  // Setting the two above switches off glibc's adaptive mmap threshold, so each frame's buffer
  // (3.7 MB at 720p) would be mapped and faulted in afresh; keep such buffers in the heap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

}  // namespace crashreel
