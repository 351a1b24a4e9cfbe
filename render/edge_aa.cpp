#include "render/edge_aa.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/kinematics/error.hpp"

namespace crashreel::render {
namespace {

constexpr std::uint8_t kLeft = 1;       // a colour step between this pixel and the one on its left
constexpr std::uint8_t kTop = 2;        // ... and the one above it
constexpr std::uint8_t kProtected = 4;  // alpha below 255 on input: left alone

// Directions of a weight: the neighbour whose colour the pixel takes some of.
constexpr int kUp = 0, kDown = 1, kToLeft = 2, kToRight = 3;

inline std::uint64_t Load8(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
constexpr std::uint64_t kEvery = 0x0101010101010101u;  // times a bit: that bit in 8 bytes

inline std::uint32_t Load(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The largest difference of R, G or B; 0 at once for equal colours (most of a frame).
inline int ColourStep(const std::uint8_t* a, const std::uint8_t* b) {
  if (((Load(a) ^ Load(b)) & 0x00FFFFFFu) == 0) return 0;  // RGBA in memory: R is the low byte
  const int dr = std::abs(a[0] - b[0]), dg = std::abs(a[1] - b[1]), db = std::abs(a[2] - b[2]);
  return std::max(dr, std::max(dg, db));
}

// The area cut from the pixel [t, t + 1] along a run (t from the run's end) by the edge line as
// MLAA reconstructs it: half a pixel off the run's boundary at the end (the middle of the
// one-pixel step there), on the boundary at the middle of the run (`half` = length / 2).
inline float Area(int t, float half) {
  const float t0 = static_cast<float>(t);
  if (t0 >= half) return 0;
  const float t1 = std::min(t0 + 1, half);
  return 0.5f * ((t1 - t0) - (t1 * t1 - t0 * t0) / (2 * half));
}

}  // namespace

EdgeSmoother::EdgeSmoother(int threshold, bool widest_vectors)
    : threshold_(threshold), widest_vectors_(widest_vectors) {
  CRASHREEL_ASSERT(threshold > 0 && threshold <= 255);
}

void EdgeSmoother::Apply(Image* image) {
  CRASHREEL_ASSERT(image != nullptr && image->width >= 0 && image->height >= 0 &&
                   image->rgba.size() == static_cast<std::size_t>(image->width) *
                                             static_cast<std::size_t>(image->height) * 4);
  const std::size_t n = static_cast<std::size_t>(image->width) * image->height;
  changed_ = 0;
  if (n == 0) return;
  edges_.resize(n);
  if (weights_size_ != n || width_ != image->width) {
    // Left uninitialised: a row is zeroed when a run first reaches it, and kept zero after
    // (Blend clears what it used), so a single still pages in only the rows with edges.
    weights_.reset(new std::uint32_t[n]);
    weights_size_ = n;
    width_ = image->width;
    row_clean_.assign(static_cast<std::size_t>(image->height), 0);
  }
  touched_.clear();
  FindEdges(image);
  RowRuns(image->width, image->height);
  ColumnRuns(image->width, image->height);
  Blend(image);
}

namespace {

// The edge bits of row y's pixels from x on, N / 4 pixels at a time (GCC vector extensions:
// N = 16 is SSE2 on x86-64, NEON elsewhere; 32 is AVX2 where the processor has it); returns
// the first pixel left for the scalar loop, and sets *protect if an alpha below 255 was seen.
template <int N>
struct Lanes;
template <>
struct Lanes<16> {
  typedef std::uint8_t Bytes __attribute__((vector_size(16)));
  typedef std::uint32_t Words __attribute__((vector_size(16)));
  typedef std::uint8_t Packed __attribute__((vector_size(4)));
};
template <>
struct Lanes<32> {
  typedef std::uint8_t Bytes __attribute__((vector_size(32)));
  typedef std::uint32_t Words __attribute__((vector_size(32)));
  typedef std::uint8_t Packed __attribute__((vector_size(8)));
};

template <int N>
__attribute__((always_inline)) inline int EdgeBitsVector(const std::uint8_t* row,
                                                         const std::uint8_t* up, std::uint8_t* e,
                                                         int x, int w, bool first_row,
                                                         std::uint8_t threshold, bool* protect) {
  using Bytes = typename Lanes<N>::Bytes;
  using Words = typename Lanes<N>::Words;
  using Packed = typename Lanes<N>::Packed;
  constexpr int kPixels = N / 4;
  const Bytes below_threshold = Bytes{} + static_cast<std::uint8_t>(threshold - 1);
  const Words rgb = Words{} + 0x00FFFFFFu, opaque = Words{} + 255u;
  const Words left_bit = Words{} + kLeft, top_bit = Words{} + kTop,
              protected_bit = Words{} + kProtected;
  Words seen = Words{};
  for (; x + kPixels <= w; x += kPixels) {
    Bytes a, l, u;
    std::memcpy(&a, row + 4 * x, N);
    std::memcpy(&l, row + 4 * x - 4, N);
    std::memcpy(&u, up + 4 * x, N);
    const Words a4 = reinterpret_cast<Words>(a), l4 = reinterpret_cast<Words>(l),
                u4 = reinterpret_cast<Words>(u);
    const Words pa = (a4 >> 24) != opaque, pl = (l4 >> 24) != opaque, pu = (u4 >> 24) != opaque;
    const Bytes dl = a > l ? a - l : l - a, du = a > u ? a - u : u - a;
    const Words step_l = (reinterpret_cast<Words>(dl > below_threshold) & rgb) != 0;
    Words step_u = (reinterpret_cast<Words>(du > below_threshold) & rgb) != 0;
    if (first_row) step_u = Words{};
    const Words bits =
        (pa & protected_bit) | (~pa & ((step_l & ~pl & left_bit) | (step_u & ~pu & top_bit)));
    const Packed packed = __builtin_convertvector(bits, Packed);
    std::memcpy(e + x, &packed, kPixels);
    seen |= pa;
  }
  for (int i = 0; i < kPixels; ++i)
    if (seen[i] != 0) *protect = true;
  return x;
}

int EdgeBits16(const std::uint8_t* row, const std::uint8_t* up, std::uint8_t* e, int x, int w,
               bool first_row, std::uint8_t threshold, bool* protect) {
  return EdgeBitsVector<16>(row, up, e, x, w, first_row, threshold, protect);
}

#if defined(__x86_64__)
// Eight pixels at a time: 720p Job A frames 1.05 -> 0.6 ms (perf, crashreel-bench).
__attribute__((target("avx2"))) int EdgeBits32(const std::uint8_t* row, const std::uint8_t* up,
                                               std::uint8_t* e, int x, int w, bool first_row,
                                               std::uint8_t threshold, bool* protect) {
  return EdgeBitsVector<32>(row, up, e, x, w, first_row, threshold, protect);
}
#endif

using EdgeBitsRow = int (*)(const std::uint8_t*, const std::uint8_t*, std::uint8_t*, int, int, bool,
                            std::uint8_t, bool*);

EdgeBitsRow BestEdgeBits() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2")) return EdgeBits32;
#endif
  return EdgeBits16;
}

}  // namespace

void EdgeSmoother::FindEdges(Image* image) {
  static const EdgeBitsRow widest = BestEdgeBits();
  const EdgeBitsRow vector_bits = widest_vectors_ ? widest : EdgeBits16;
  const int w = image->width, h = image->height;
  const std::size_t stride = static_cast<std::size_t>(w) * 4;
  bool any_protected = false;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = image->rgba.data() + stride * y;
    const std::uint8_t* up = y > 0 ? row - stride : row;  // row 0 has no top edges
    std::uint8_t* e = edges_.data() + static_cast<std::size_t>(w) * y;
    // Pixel 0 has no left neighbour.
    const auto scalar = [&](int x) {
      const std::uint8_t* p = row + 4 * x;
      if (p[3] != 255) {
        any_protected = true;
        return kProtected;
      }
      std::uint8_t bits = 0;
      if (x > 0 && p[-1] == 255 && ColourStep(p, p - 4) >= threshold_) bits |= kLeft;
      if (y > 0 && up[4 * x + 3] == 255 && ColourStep(p, up + 4 * x) >= threshold_) bits |= kTop;
      return bits;
    };
    e[0] = scalar(0);
    int x = vector_bits(row, up, e, 1, w, y == 0, static_cast<std::uint8_t>(threshold_),
                        &any_protected);
    for (; x < w; ++x) e[x] = scalar(x);
  }
  // Alpha is read above as the mask; only now can it be made opaque.
  if (!any_protected) return;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  for (std::size_t i = 0; i < n; ++i)
    if (edges_[i] & kProtected) image->rgba[4 * i + 3] = 255;
}

// Horizontal edges (a pixel differs from the one above), in runs along each row.
void EdgeSmoother::RowRuns(int w, int h) {
  const auto left_edge = [&](int x, int y) {
    return y >= 0 && y < h && x > 0 && x < w &&
           (edges_[static_cast<std::size_t>(y) * w + x] & kLeft) != 0;
  };
  // The step at column boundary c of a run on the boundary above row y: +1 a one-pixel step in
  // the row above, -1 in the row below, 0 none (no step, or a longer vertical edge: a corner
  // or a steep edge, which the column pass reads).
  const auto step = [&](int c, int y) {
    if (left_edge(c, y - 1) && !left_edge(c, y) && !left_edge(c, y - 2)) return 1;
    if (left_edge(c, y) && !left_edge(c, y - 1) && !left_edge(c, y + 1)) return -1;
    return 0;
  };
  for (int y = 1; y < h; ++y) {
    const std::uint8_t* e = edges_.data() + static_cast<std::size_t>(y) * w;
    int x = 0;
    while (x < w) {
      // Rows are mostly empty: 32, then 8 pixels at a time (32 halves the scan of Job A).
      if (x + 32 <= w &&
          ((Load8(e + x) | Load8(e + x + 8) | Load8(e + x + 16) | Load8(e + x + 24)) &
           kEvery * kTop) == 0) {
        x += 32;
        continue;
      }
      if (x + 8 <= w && (Load8(e + x) & kEvery * kTop) == 0) {
        x += 8;
        continue;
      }
      if (!(e[x] & kTop)) {
        ++x;
        continue;
      }
      const int a = x;
      while (x < w && (e[x] & kTop)) ++x;
      const int b = x, length = b - a;
      const int at_a = step(a, y), at_b = step(b, y);
      const float half = 0.5f * static_cast<float>(length);
      if (at_a == 0 && at_b == 0) continue;
      CleanRows(y - 1, y + 1);
      const std::size_t above = static_cast<std::size_t>(y - 1) * w, below = above + w;
      for (int t = 0; t < length && static_cast<float>(t) < half; ++t) {
        const float area = Area(t, half);
        // A step above: the pixel above takes colour from the one below; and the reverse.
        if (at_a > 0) AddWeight(above + a + t, kDown, area);
        if (at_a < 0) AddWeight(below + a + t, kUp, area);
        if (at_b > 0) AddWeight(above + b - 1 - t, kDown, area);
        if (at_b < 0) AddWeight(below + b - 1 - t, kUp, area);
      }
    }
  }
}

// Vertical edges (a pixel differs from the one on its left), in runs down each column, found
// in one sweep over the rows (a run is open in a column until a row without the edge).
void EdgeSmoother::ColumnRuns(int w, int h) {
  const auto top_edge = [&](int x, int y) {
    return x >= 0 && x < w && y > 0 && y < h &&
           (edges_[static_cast<std::size_t>(y) * w + x] & kTop) != 0;
  };
  // As in RowRuns, transposed: +1 a one-pixel step in the column on the left, -1 on the right.
  const auto step = [&](int x, int r) {
    if (top_edge(x - 1, r) && !top_edge(x, r) && !top_edge(x - 2, r)) return 1;
    if (top_edge(x, r) && !top_edge(x - 1, r) && !top_edge(x + 1, r)) return -1;
    return 0;
  };
  const auto run = [&](int x, int a, int b) {
    const int length = b - a, at_a = step(x, a), at_b = step(x, b);
    if (at_a == 0 && at_b == 0) return;
    CleanRows(a, b);
    const float half = 0.5f * static_cast<float>(length);
    for (int t = 0; t < length && static_cast<float>(t) < half; ++t) {
      const float area = Area(t, half);
      const std::size_t top = static_cast<std::size_t>(a + t) * w + x;
      const std::size_t bottom = static_cast<std::size_t>(b - 1 - t) * w + x;
      if (at_a > 0) AddWeight(top - 1, kToRight, area);
      if (at_a < 0) AddWeight(top, kToLeft, area);
      if (at_b > 0) AddWeight(bottom - 1, kToRight, area);
      if (at_b < 0) AddWeight(bottom, kToLeft, area);
    }
  };
  column_start_.assign(static_cast<std::size_t>(w), -1);
  column_open_.assign(static_cast<std::size_t>(w) + 8, 0);
  for (int y = 0; y <= h; ++y) {
    const std::uint8_t* e = edges_.data() + static_cast<std::size_t>(std::min(y, h - 1)) * w;
    const std::uint64_t mask = y < h ? kEvery * kLeft : 0;
    for (int x = 1; x < w;) {
      // Columns with neither an edge in this row nor a run open above: nothing to do (32, then
      // eight at a time).
      const std::uint8_t* open = column_open_.data() + x;
      if (x + 32 <= w &&
          (((Load8(e + x) | Load8(e + x + 8) | Load8(e + x + 16) | Load8(e + x + 24)) & mask) |
           Load8(open) | Load8(open + 8) | Load8(open + 16) | Load8(open + 24)) == 0) {
        x += 32;
        continue;
      }
      if (x + 8 <= w && ((Load8(e + x) & mask) | Load8(open)) == 0) {
        x += 8;
        continue;
      }
      const bool edge = (e[x] & mask) != 0;
      int& start = column_start_[x];
      if (edge) {
        if (start < 0) {
          start = y;
          column_open_[x] = 1;
        }
      } else if (start >= 0) {
        run(x, start, y);
        start = -1;
        column_open_[x] = 0;
      }
      ++x;
    }
  }
}

void EdgeSmoother::CleanRows(int first, int end) {
  for (int y = first; y < end; ++y)
    if (!row_clean_[static_cast<std::size_t>(y)]) {
      std::memset(weights_.get() + static_cast<std::size_t>(y) * width_, 0,
                  sizeof(std::uint32_t) * static_cast<std::size_t>(width_));
      row_clean_[static_cast<std::size_t>(y)] = 1;
    }
}

void EdgeSmoother::AddWeight(std::size_t pixel, int direction, float weight) {
  const int add = static_cast<int>(weight * 256.0f + 0.5f);
  if (add <= 0) return;
  std::uint32_t& packed = weights_[pixel];
  if (packed == 0) touched_.push_back(static_cast<std::uint32_t>(pixel));
  const int shift = 8 * direction;
  const int now = std::min(255, static_cast<int>((packed >> shift) & 255u) + add);
  packed = (packed & ~(255u << shift)) | (static_cast<std::uint32_t>(now) << shift);
}

void EdgeSmoother::Blend(Image* image) {
  const int w = image->width;
  std::uint8_t* px = image->rgba.data();
  const std::ptrdiff_t offset[4] = {-4 * static_cast<std::ptrdiff_t>(w),
                                    4 * static_cast<std::ptrdiff_t>(w), -4, 4};
  blended_.resize(touched_.size() * 3);
  // New colours from the old ones first, then written: a neighbour is always read unchanged.
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const std::uint32_t packed = weights_[touched_[k]];
    const std::uint8_t* c = px + static_cast<std::size_t>(touched_[k]) * 4;
    float weight[4], total = 0;
    for (int d = 0; d < 4; ++d) total += weight[d] = static_cast<float>((packed >> (8 * d)) & 255u);
    // Steps on several sides of one pixel (a one-pixel sliver) can ask for more than all of it.
    const float scale = total > 256.0f ? 1.0f / total : 1.0f / 256.0f;
    for (int ch = 0; ch < 3; ++ch) {
      float v = static_cast<float>(c[ch]) * (1.0f - total * scale);
      for (int d = 0; d < 4; ++d)
        if (weight[d] > 0) v += weight[d] * scale * static_cast<float>(c[offset[d] + ch]);
      blended_[3 * k + ch] = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
    }
  }
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    std::memcpy(px + static_cast<std::size_t>(touched_[k]) * 4, &blended_[3 * k], 3);
    weights_[touched_[k]] = 0;
  }
  changed_ = touched_.size();
}

}  // namespace crashreel::render
