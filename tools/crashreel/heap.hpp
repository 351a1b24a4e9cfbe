#pragma once
/// @file
/// glibc heap settings for crashreel's work: large buffers allocated and freed over and over
/// (llvmpipe's per-frame buffers, a reader's file bytes). Called first thing by crashreel's main
/// and by the benchmarks, so that they measure what crashreel does.

#include <malloc.h>
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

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

/// Faults in `bytes` of the heap as transparent huge pages, for a command about to load
/// geometry and draw (still, render, demo): what it allocates next reuses them, because the heap
/// is never trimmed (above). On the development machines a 4 KiB page fault costs about 12 us
/// and a 1080p still of the demo took 17,700 of them, half inside assimp 5.2's OBJ importer,
/// which fills a 16 MB line buffer for every file; 64 MB made this way cut them to about 5,000
/// (measured with `perf stat -e page-faults`; docs/rendering-notes.md). Does nothing where the
/// kernel offers no huge pages on request (THP "never"): touching small pages ahead would only
/// move the cost.
inline void PrefaultHeap(std::size_t bytes) {
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[always]") == std::string::npos && mode.find("[madvise]") == std::string::npos)
    return;
  // Blocks below the mmap threshold come from the heap; freed together they merge into its top.
  constexpr std::size_t kBlock = 30u << 20;
  constexpr std::uintptr_t kHuge = 2u << 20;
  std::vector<void*> blocks;
  for (std::size_t done = 0; done < bytes; done += kBlock) {
    void* block = std::malloc(kBlock);
    if (!block) break;
    blocks.push_back(block);
    const auto start = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t first = (start + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (start + kBlock) & ~(kHuge - 1);
    if (end <= first || madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE) != 0)
      continue;
    // One write per huge page faults it in whole (the kernel zeroes it).
    for (std::uintptr_t page = first; page < end; page += kHuge)
      *reinterpret_cast<volatile char*>(page) = 0;
  }
  for (auto block = blocks.rbegin(); block != blocks.rend(); ++block) std::free(*block);
}

}  // namespace crashreel
