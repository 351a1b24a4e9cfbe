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
#include <thread>
#include <utility>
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
///
/// The faulting (the kernel zeroing 2 MB pages, about 0.1 s for 64 MB here) happens on a thread
/// of its own while the command loads its scene (MADV_POPULATE_WRITE, Linux 5.14: the pages
/// are made present without their contents changing, so the command may already be using
/// them); where the kernel lacks it, this thread touches them first, as before. Joined when
/// this object goes.
class HeapPrefault {
 public:
  explicit HeapPrefault(std::size_t bytes) {
    std::string mode;
    std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
    if (mode.find("[always]") == std::string::npos && mode.find("[madvise]") == std::string::npos)
      return;
    // Blocks below the mmap threshold come from the heap; freed together they merge into its
    // top, which stays mapped (never trimmed).
    constexpr std::size_t kBlock = 30u << 20;
    constexpr std::uintptr_t kHuge = 2u << 20;
    std::vector<void*> blocks;
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> huge;  // [first, end), aligned
    for (std::size_t done = 0; done < bytes; done += kBlock) {
      void* block = std::malloc(kBlock);
      if (!block) break;
      blocks.push_back(block);
      const auto start = reinterpret_cast<std::uintptr_t>(block);
      const std::uintptr_t first = (start + kHuge - 1) & ~(kHuge - 1);
      const std::uintptr_t end = (start + kBlock) & ~(kHuge - 1);
      if (end > first && madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE) == 0)
        huge.emplace_back(first, end);
    }
    // The first huge page here, before the blocks are freed: where the kernel cannot populate
    // (before 5.14), every page is touched here instead, as it may still be written.
    const bool populate = !huge.empty() && madvise(reinterpret_cast<void*>(huge[0].first), kHuge,
                                                   MADV_POPULATE_WRITE) == 0;
    if (!populate)
      for (const auto& [first, end] : huge)
        for (std::uintptr_t page = first; page < end; page += kHuge)
          *reinterpret_cast<volatile char*>(page) = 0;  // one write faults the huge page in
    for (auto block = blocks.rbegin(); block != blocks.rend(); ++block) std::free(*block);
    if (populate)
      thread_ = std::thread([huge] {
        for (const auto& [first, end] : huge)
          madvise(reinterpret_cast<void*>(first), end - first, MADV_POPULATE_WRITE);
      });
  }
  ~HeapPrefault() {
    if (thread_.joinable()) thread_.join();
  }
  HeapPrefault(const HeapPrefault&) = delete;
  HeapPrefault& operator=(const HeapPrefault&) = delete;

 private:
  std::thread thread_;
};

}  // namespace crashreel
