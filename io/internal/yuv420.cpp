#include "io/internal/yuv420.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "sim/kinematics/error.hpp"

namespace crashreel::internal {
namespace {

// ITU-R BT.709-6, items 3.2-3.3 (luma weights) and 4.6 (8-bit limited range: Y' 16..235 over
// 219 levels, Cb and Cr 128 -+ 112 over 224).
constexpr double kKr = 0.2126;
constexpr double kKb = 0.0722;
constexpr double kKg = 1.0 - kKr - kKb;
constexpr double kYScale = 219.0 / 255.0;
constexpr double kCScale = 224.0 / 255.0;

// Luma in 15-bit fixed point (each weight's rounding is under 0.01 of a level at full scale).
constexpr int kYShift = 15;
constexpr int Fixed(double v, int shift) {
  const double s = v * static_cast<double>(1 << shift);
  return static_cast<int>(s < 0 ? s - 0.5 : s + 0.5);
}
constexpr int kYr = Fixed(kKr * kYScale, kYShift);
constexpr int kYg = Fixed(kKg * kYScale, kYShift);
constexpr int kYb = Fixed(kKb * kYScale, kYShift);
constexpr int kYBias = (16 << kYShift) + (1 << (kYShift - 1));

// The chroma filters: the Keys cubic with a = -0.6 stretched twice (k(t / 2) / 2), sampled
// where 4:2:0 "left" siting puts the luma samples around a chroma sample. Across: cosited with
// the even column, taps at -3..3 of k(1.5), k(1), k(0.5), k(0) = -0.075, 0, 0.575, 1, in
// eightieths [-3, 0, 23, 40, 23, 0, -3]. Down: centred between rows 2i and 2i + 1, taps at
// rows 2i - 3 .. 2i + 4 of k(1.75), k(1.25), k(0.75), k(0.25) = -0.028125, -0.084375, 0.240625,
// 0.871875, in 640ths [-9, -27, 77, 279, 279, 77, -27, -9]. (swscale's SWS_BICUBIC makes the
// same, tests/io/yuv420_test.cpp.)
constexpr int kH0 = 40, kH1 = 23, kH3 = -3;                              // sum 80
constexpr std::array<int, 8> kV = {-9, -27, 77, 279, 279, 77, -27, -9};  // sum 640

// The filtered channels S (sum of 51200 x the value) are shifted down 6 bits (1/800 of a level)
// and weighed in 22-bit fixed point, which keeps every sum inside 32 bits.
constexpr int kSShift = 6;
constexpr int kCShift = 22;
constexpr int ChromaWeight(double w) { return Fixed(w * kCScale / 800.0, kCShift); }
constexpr int kCbR = ChromaWeight(-kKr / (2 * (1 - kKb)));
constexpr int kCbG = ChromaWeight(-kKg / (2 * (1 - kKb)));
constexpr int kCbB = ChromaWeight(0.5);
constexpr int kCrR = ChromaWeight(0.5);
constexpr int kCrG = ChromaWeight(-kKg / (2 * (1 - kKr)));
constexpr int kCrB = ChromaWeight(-kKb / (2 * (1 - kKr)));
constexpr int kCBias = (128 << kCShift) + (1 << (kCShift - 1));

inline std::uint8_t Clamp8(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

inline std::uint8_t Luma(const std::uint8_t* p) {
  return Clamp8((kYr * p[0] + kYg * p[1] + kYb * p[2] + kYBias) >> kYShift);
}

// One row's chroma inputs: for each even column j, 80 x the horizontally filtered R, G, B, A
// (A unused), as 16-bit integers (at most 86 x 255).
using FilteredRow = std::vector<std::int16_t>;

// Scratch for one picture: the filtered rows a chroma row needs (ring of 8) and a row's even and
// odd pixels widened to 16 bits.
struct Scratch {
  std::array<FilteredRow, 8> rows;
  std::vector<std::int16_t> even, odd;  // odd has two pixels before column 0 and one after
};

// Scalar pieces (the baseline, and the ends of rows for the vector path).

void LumaRowScalar(const std::uint8_t* rgba, int from, int to, std::uint8_t* y) {
  for (int x = from; x < to; ++x) y[x] = Luma(rgba + 4 * x);
}

void SplitScalar(const std::uint8_t* rgba, int from_pair, int to_pair, Scratch* s) {
  for (int j = from_pair; j < to_pair; ++j)
    for (int c = 0; c < 4; ++c) {
      s->even[4 * j + c] = rgba[8 * j + c];
      s->odd[4 * (j + 2) + c] = rgba[8 * j + 4 + c];
    }
}

void PadOdd(int pairs, Scratch* s) {
  for (int c = 0; c < 4; ++c) {
    s->odd[c] = s->odd[4 + c] = s->even[c];                     // columns -3 and -1 repeat column 0
    s->odd[4 * (pairs + 2) + c] = s->odd[4 * (pairs + 1) + c];  // column w + 1 repeats w - 1
  }
}

void FilterAcrossScalar(const Scratch& s, int from_pair, int to_pair, std::int16_t* out) {
  const std::int16_t* o = s.odd.data() + 8;  // o[4 * j] is column 2j + 1
  for (int j = from_pair; j < to_pair; ++j)
    for (int c = 0; c < 4; ++c) {
      const int k = 4 * j + c;
      out[k] = static_cast<std::int16_t>(kH0 * s.even[k] + kH1 * (o[k] + o[k - 4]) +
                                         kH3 * (o[k + 4] + o[k - 8]));
    }
}

void ChromaScalar(const std::array<const std::int16_t*, 8>& rows, int from_pair, int to_pair,
                  std::uint8_t* u, std::uint8_t* v) {
  for (int j = from_pair; j < to_pair; ++j) {
    std::array<int, 3> t{};
    for (int c = 0; c < 3; ++c) {
      int sum = 0;
      for (int r = 0; r < 8; ++r) sum += kV[r] * rows[r][4 * j + c];
      t[c] = sum >> kSShift;
    }
    u[j] = Clamp8((kCbR * t[0] + kCbG * t[1] + kCbB * t[2] + kCBias) >> kCShift);
    v[j] = Clamp8((kCrR * t[0] + kCrG * t[1] + kCrB * t[2] + kCBias) >> kCShift);
  }
}

struct RowKernels {
  // Luma of the row and its pixels split into `even` and `odd` (pixels [0, width)).
  void (*split)(const std::uint8_t* rgba, int width, std::uint8_t* y, Scratch* s);
  void (*across)(const Scratch& s, int pairs, std::int16_t* out);
  void (*down)(const std::array<const std::int16_t*, 8>& rows, int pairs, std::uint8_t* u,
               std::uint8_t* v);
};

void SplitRowScalar(const std::uint8_t* rgba, int width, std::uint8_t* y, Scratch* s) {
  LumaRowScalar(rgba, 0, width, y);
  SplitScalar(rgba, 0, width / 2, s);
}
void AcrossRowScalar(const Scratch& s, int pairs, std::int16_t* out) {
  FilterAcrossScalar(s, 0, pairs, out);
}
void DownRowScalar(const std::array<const std::int16_t*, 8>& rows, int pairs, std::uint8_t* u,
                   std::uint8_t* v) {
  ChromaScalar(rows, 0, pairs, u, v);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) inline __m256i Load(const std::int16_t* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}

// Sixteen pixels a step: 8-bit RGBA widened to 16 bits, luma by pairwise multiply-add, the even
// and odd pixels taken apart for the chroma filters.
__attribute__((target("avx2"))) void SplitRowAvx2(const std::uint8_t* rgba, int width,
                                                  std::uint8_t* y, Scratch* s) {
  const __m256i weights =
      _mm256_setr_epi16(kYr, kYg, kYb, 0, kYr, kYg, kYb, 0, kYr, kYg, kYb, 0, kYr, kYg, kYb, 0);
  const __m256i bias = _mm256_set1_epi32(kYBias);
  // hadd leaves pixels as 0 1 4 5 | 2 3 6 7 (and 8 9 12 13 | 10 11 14 15): after the packs,
  // bytes 0 1 4 5 8 9 12 13 2 3 6 7 10 11 14 15 in the low 128 bits.
  const __m128i order = _mm_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    __m256i luma[2];  // NOLINT(modernize-avoid-c-arrays): std::array drops the vector attributes
    for (int half = 0; half < 2; ++half) {
      const __m256i px =
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rgba + 4 * (x + 8 * half)));
      const __m256i a = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(px));       // pixels 0-3
      const __m256i b = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(px, 1));  // pixels 4-7
      const int j = (x + 8 * half) / 2;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(s->even.data() + 4 * j),
                          _mm256_permute4x64_epi64(_mm256_unpacklo_epi64(a, b), 0xD8));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(s->odd.data() + 4 * (j + 2)),
                          _mm256_permute4x64_epi64(_mm256_unpackhi_epi64(a, b), 0xD8));
      const __m256i sums =
          _mm256_hadd_epi32(_mm256_madd_epi16(a, weights), _mm256_madd_epi16(b, weights));
      luma[half] = _mm256_srai_epi32(_mm256_add_epi32(sums, bias), kYShift);
    }
    const __m256i words = _mm256_packs_epi32(luma[0], luma[1]);
    const __m256i bytes = _mm256_permute4x64_epi64(_mm256_packus_epi16(words, words), 0x08);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + x),
                     _mm_shuffle_epi8(_mm256_castsi256_si128(bytes), order));
  }
  LumaRowScalar(rgba, x, width, y);
  SplitScalar(rgba, x / 2, width / 2, s);
}

// Four chroma columns (16 values) a step.
__attribute__((target("avx2"))) void AcrossRowAvx2(const Scratch& s, int pairs, std::int16_t* out) {
  const std::int16_t* o = s.odd.data() + 8;
  const __m256i h0 = _mm256_set1_epi16(kH0), h1 = _mm256_set1_epi16(kH1),
                h3 = _mm256_set1_epi16(kH3);
  int j = 0;
  for (; j + 4 <= pairs; j += 4) {
    const int k = 4 * j;
    const __m256i sum = _mm256_add_epi16(
        _mm256_mullo_epi16(Load(s.even.data() + k), h0),
        _mm256_add_epi16(
            _mm256_mullo_epi16(_mm256_add_epi16(Load(o + k), Load(o + k - 4)), h1),
            _mm256_mullo_epi16(_mm256_add_epi16(Load(o + k + 4), Load(o + k - 8)), h3)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + k), sum);
  }
  FilterAcrossScalar(s, j, pairs, out);
}

// Sixteen chroma columns a step: the eight rows by pairs (multiply-add of interleaved rows) to
// 32 bits, shifted, then the two 3-term weighted sums by horizontal adds.
__attribute__((target("avx2"))) void DownRowAvx2(const std::array<const std::int16_t*, 8>& rows,
                                                 int pairs, std::uint8_t* u, std::uint8_t* v) {
  __m256i taps[4];  // NOLINT(modernize-avoid-c-arrays)
  for (int p = 0; p < 4; ++p)
    taps[p] = _mm256_set1_epi32(static_cast<int>((static_cast<std::uint32_t>(kV[2 * p + 1]) << 16) |
                                                 (static_cast<std::uint32_t>(kV[2 * p]) & 0xFFFF)));
  const __m256i cb = _mm256_setr_epi32(kCbR, kCbG, kCbB, 0, kCbR, kCbG, kCbB, 0);
  const __m256i cr = _mm256_setr_epi32(kCrR, kCrG, kCrB, 0, kCrR, kCrG, kCrB, 0);
  const __m256i bias = _mm256_set1_epi32(kCBias);
  // After three hadds a group of four columns reads Cb0 Cb1 Cr0 Cr1 | Cb2 Cb3 Cr2 Cr3.
  const __m256i gather = _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7);
  int j = 0;
  for (; j + 16 <= pairs; j += 16) {
    __m256i group[4];  // NOLINT(modernize-avoid-c-arrays)
    for (int q = 0; q < 4; ++q) {
      const int k = 4 * (j + 4 * q);
      __m256i lo = _mm256_setzero_si256(), hi = _mm256_setzero_si256();
      for (int p = 0; p < 4; ++p) {
        const __m256i a = Load(rows[2 * p] + k), b = Load(rows[2 * p + 1] + k);
        lo = _mm256_add_epi32(lo, _mm256_madd_epi16(_mm256_unpacklo_epi16(a, b), taps[p]));
        hi = _mm256_add_epi32(hi, _mm256_madd_epi16(_mm256_unpackhi_epi16(a, b), taps[p]));
      }
      lo = _mm256_srai_epi32(lo, kSShift);  // columns 0 | 2 of the four, R G B A
      hi = _mm256_srai_epi32(hi, kSShift);  // columns 1 | 3
      const __m256i b2 = _mm256_hadd_epi32(_mm256_mullo_epi32(lo, cb), _mm256_mullo_epi32(hi, cb));
      const __m256i r2 = _mm256_hadd_epi32(_mm256_mullo_epi32(lo, cr), _mm256_mullo_epi32(hi, cr));
      const __m256i sums = _mm256_add_epi32(_mm256_hadd_epi32(b2, r2), bias);
      group[q] = _mm256_permutevar8x32_epi32(_mm256_srai_epi32(sums, kCShift), gather);
    }
    // Each group: Cb of its four columns | their Cr.
    const __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(group[0], group[1]),
                                              _mm256_packs_epi32(group[2], group[3]));
    // bytes: Cb 0-3 4-7 8-11 12-15 | Cr 0-3 4-7 8-11 12-15.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(u + j), _mm256_castsi256_si128(bytes));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(v + j), _mm256_extracti128_si256(bytes, 1));
  }
  ChromaScalar(rows, j, pairs, u, v);
}
#endif

RowKernels BestKernels() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2")) return {SplitRowAvx2, AcrossRowAvx2, DownRowAvx2};
#endif
  return {SplitRowScalar, AcrossRowScalar, DownRowScalar};
}

}  // namespace

bool Yuv420VectorsAvailable() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

void RgbaToYuv420Bt709(const std::uint8_t* rgba, int width, int height, const Yuv420Planes& out,
                       bool widest_vectors) {
  CRASHREEL_ASSERT(width >= 2 && height >= 2 && width % 2 == 0 && height % 2 == 0);
  static const RowKernels widest = BestKernels();
  const RowKernels k =
      widest_vectors ? widest : RowKernels{SplitRowScalar, AcrossRowScalar, DownRowScalar};
  const int pairs = width / 2;
  thread_local Scratch s;  // the encoder's thread converts every frame
  const std::size_t values = 4 * static_cast<std::size_t>(pairs);
  s.even.resize(values);
  s.odd.resize(values + 12);
  for (FilteredRow& row : s.rows) row.resize(values);
  const std::size_t stride = 4 * static_cast<std::size_t>(width);
  int done = 0;  // rows filtered across so far
  const auto filter_through = [&](int last) {
    for (; done <= last; ++done) {
      k.split(rgba + stride * static_cast<std::size_t>(done), width,
              out.y + static_cast<std::ptrdiff_t>(out.y_stride) * done, &s);
      PadOdd(pairs, &s);
      k.across(s, pairs, s.rows[static_cast<std::size_t>(done % 8)].data());
    }
  };
  for (int i = 0; i < height / 2; ++i) {
    // Rows 2i - 3 .. 2i + 4, the picture's edge rows repeated; at most eight distinct rows, so
    // the ring of eight holds them all.
    filter_through(std::min(height - 1, 2 * i + 4));
    std::array<const std::int16_t*, 8> rows;
    for (int r = 0; r < 8; ++r)
      rows[static_cast<std::size_t>(r)] =
          s.rows[static_cast<std::size_t>(std::clamp(2 * i - 3 + r, 0, height - 1) % 8)].data();
    k.down(rows, pairs, out.u + static_cast<std::ptrdiff_t>(out.u_stride) * i,
           out.v + static_cast<std::ptrdiff_t>(out.v_stride) * i);
  }
}

}  // namespace crashreel::internal
