#include "sim/kinematics/bulk_memory.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "sim/kinematics/run.hpp"

namespace crashreel {
namespace {

using Doubles = std::vector<double, BulkAllocator<double>>;

TEST(BulkArena, HandsOutAlignedMemoryFromTheFrontUntilFull) {
  BulkArena arena(100);  // rounded up to one 2 MiB huge page
  void* a = arena.Allocate(3, 1);
  void* b = arena.Allocate(8, 8);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % (std::uintptr_t{2} << 20), 0u);
  EXPECT_EQ(static_cast<char*>(b) - static_cast<char*>(a), 8);  // 3 bytes, then aligned to 8
  EXPECT_TRUE(arena.Owns(a));
  EXPECT_TRUE(arena.Owns(b));
  EXPECT_EQ(arena.Allocate(std::size_t{2} << 20, 1), nullptr);  // no room for 2 MiB more
  int outside = 0;
  EXPECT_FALSE(arena.Owns(&outside));
}

TEST(BulkArena, AnEmptyArenaFallsBackToTheHeap) {
  auto arena = std::make_shared<BulkArena>(0);
  EXPECT_EQ(arena->Allocate(8, 8), nullptr);
  Doubles v{BulkAllocator<double>(arena)};
  v.assign(1000, 2.5);
  EXPECT_FALSE(arena->Owns(v.data()));
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), 0.0), 2500.0);
}

TEST(BulkAllocator, VectorsShareTheArenaAndKeepItAlive) {
  auto arena = std::make_shared<BulkArena>(2 * 1000 * sizeof(double));
  std::weak_ptr<BulkArena> watch = arena;
  Doubles a{BulkAllocator<double>(arena)}, b{BulkAllocator<double>(arena)};
  a.resize(1000, 1.0);
  b.resize(1000, 2.0);
  EXPECT_TRUE(arena->Owns(a.data()));
  EXPECT_TRUE(arena->Owns(b.data()));
  EXPECT_EQ(b.data() - a.data(), 1000);
  // Growing past the arena moves the elements to the heap, values intact.
  b.resize(300000, 3.0);  // 2.4 MB: more than the arena's one huge page
  EXPECT_FALSE(arena->Owns(b.data()));
  EXPECT_EQ(b[999], 2.0);
  EXPECT_EQ(b[299999], 3.0);
  arena.reset();
  EXPECT_FALSE(watch.expired());  // the vectors hold it
  // A copy takes heap memory and does not hold the arena.
  const Doubles copy = a;
  EXPECT_EQ(copy.get_allocator().arena(), nullptr);
  EXPECT_EQ(copy[500], 1.0);
  // Move assignment takes the other's memory and allocator; the arena lives while any holds it.
  Doubles c;
  c = std::move(a);
  EXPECT_EQ(c[0], 1.0);
  EXPECT_FALSE(watch.expired());
  c = Doubles();
  b = Doubles();
  a = Doubles();
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(copy[999], 1.0);
}

TEST(BulkAllocator, PointTracksCopyAndMoveWithTheirPositions) {
  auto arena = std::make_shared<BulkArena>(10 * sizeof(Eigen::Vector3d));
  PointTrack p;
  p.name = "M1";
  p.positions = PointPositions(BulkAllocator<Eigen::Vector3d>(arena));
  p.positions.resize(10, Eigen::Vector3d(1, 2, 3));
  arena.reset();
  PointTrack copy = p;
  std::vector<PointTrack> moved;
  moved.push_back(std::move(p));
  EXPECT_EQ(copy.positions[9], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(moved[0].positions[9], Eigen::Vector3d(1, 2, 3));
  EXPECT_NE(moved[0].positions.get_allocator().arena(), nullptr);
}

}  // namespace
}  // namespace crashreel
