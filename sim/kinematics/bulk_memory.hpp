#pragma once
/// @file
/// Memory for the large sample arrays a reader fills at once (a 10-minute, 200-marker C3D file
/// holds 275 MiB of positions). Allocated a page at a time, such arrays cost more in page faults
/// than in decoding: on the 2-core development machines a 4 KiB fault costs about 12 us, so
/// first touching 275 MiB takes 0.9 s, against 25 ms when the same memory comes as 2 MiB
/// transparent huge pages (measured there, kernel 6.18, THP "madvise"). A BulkArena is one
/// mapping, advised for huge pages, that a reader sizes for all its arrays and hands out from
/// the front; the arrays keep it alive through their allocator and it is unmapped when the last
/// one goes.

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>

namespace crashreel {

class BulkArena {
 public:
  /// Room for `bytes` (rounded up to whole huge pages).
  explicit BulkArena(std::size_t bytes);
  ~BulkArena();
  BulkArena(const BulkArena&) = delete;
  BulkArena& operator=(const BulkArena&) = delete;

  /// `bytes` aligned to `alignment` from the arena, or nullptr when it has no room left.
  void* Allocate(std::size_t bytes, std::size_t alignment);
  bool Owns(const void* p) const {
    const auto* c = static_cast<const std::byte*>(p);
    return base_ != nullptr && c >= base_ && c < base_ + size_;
  }

 private:
  std::byte* base_ = nullptr;  // nullptr when the mapping failed: every Allocate falls back
  std::size_t size_ = 0;
  std::size_t mapped_ = 0;
  void* mapping_ = nullptr;
  std::atomic<std::size_t> used_{0};
};

/// std::allocator, except that an allocator made from an arena takes its memory from it (and
/// from the heap once the arena is full). Copies of a container get the plain heap allocator.
template <typename T>
class BulkAllocator {
 public:
  using value_type = T;
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  using is_always_equal = std::false_type;

  BulkAllocator() = default;
  explicit BulkAllocator(std::shared_ptr<BulkArena> arena) : arena_(std::move(arena)) {}
  template <typename U>
  BulkAllocator(const BulkAllocator<U>& other) : arena_(other.arena()) {}  // NOLINT

  T* allocate(std::size_t n) {
    if (arena_)
      if (void* p = arena_->Allocate(n * sizeof(T), alignof(T))) return static_cast<T*>(p);
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (arena_ && arena_->Owns(p)) return;  // the arena goes as a whole
    std::allocator<T>().deallocate(p, n);
  }
  BulkAllocator select_on_container_copy_construction() const { return {}; }

  const std::shared_ptr<BulkArena>& arena() const { return arena_; }
  template <typename U>
  bool operator==(const BulkAllocator<U>& other) const {
    return arena_ == other.arena();
  }

 private:
  std::shared_ptr<BulkArena> arena_;
};

// ---- implementation ----

namespace bulk_detail {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline std::size_t RoundUp(std::size_t v, std::size_t to) { return (v + to - 1) / to * to; }
}  // namespace bulk_detail

inline BulkArena::BulkArena(std::size_t bytes) {
  if (bytes == 0) return;
  size_ = bulk_detail::RoundUp(bytes, bulk_detail::kHugePage);
  // One huge page more than needed, so that the arena can start on a huge-page boundary.
  mapped_ = size_ + bulk_detail::kHugePage;
  void* map = ::mmap(nullptr, mapped_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) {
    size_ = 0;
    return;
  }
  mapping_ = map;
  const auto start =
      bulk_detail::RoundUp(reinterpret_cast<std::uintptr_t>(map), bulk_detail::kHugePage);
  base_ = reinterpret_cast<std::byte*>(start);
  // Advice only: without transparent huge pages the arena still works, at 4 KiB a fault.
  ::madvise(base_, size_, MADV_HUGEPAGE);
}

inline BulkArena::~BulkArena() {
  if (mapping_ != nullptr) ::munmap(mapping_, mapped_);
}

inline void* BulkArena::Allocate(std::size_t bytes, std::size_t alignment) {
  if (base_ == nullptr) return nullptr;
  std::size_t used = used_.load(std::memory_order_relaxed);
  for (;;) {
    const std::size_t start = bulk_detail::RoundUp(used, alignment);
    if (start > size_ || bytes > size_ - start) return nullptr;
    if (used_.compare_exchange_weak(used, start + bytes, std::memory_order_relaxed))
      return base_ + start;
  }
}

}  // namespace crashreel
