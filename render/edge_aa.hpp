#pragma once
/// @file
/// Anti-aliasing of a rendered frame after the fact, on the CPU: morphological anti-aliasing
/// (MLAA; A. Reshetov, "Morphological antialiasing", HPG 2009, and the pattern rules of
/// J. Jimenez et al., "Practical morphological antialiasing", GPU Pro 2, 2011). Colour steps
/// between neighbouring pixels are found, joined into runs along rows and columns, and each
/// run's staircase is read as the straight edge that drew it: the line through the middle of
/// the one-pixel steps at its ends. Each pixel along the run takes its neighbour's colour in
/// proportion to the area that line cuts from it.
///
/// Why here and not in GL: on llvmpipe the same work as a shader pass (Mesa's own
/// pp_jimenezmlaa_color) cost 42 ms a 720p frame and 2x2 supersampling 25 ms more than none,
/// where this costs about 1-2 ms (docs/rendering-notes.md).

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::render {

/// Reusable scratch for one frame size (one per thread; not thread-safe).
class EdgeSmoother {
 public:
  /// A pixel pair is an edge when one of R, G, B differs by at least `threshold` (of 255).
  /// `widest_vectors` false: the finding of edges keeps to the baseline instruction set (SSE2
  /// on x86-64) where the processor offers wider ones (AVX2); the result is the same (tests).
  explicit EdgeSmoother(int threshold = kDefaultThreshold, bool widest_vectors = true);

  /// Smooths `image` in place. Pixels whose alpha is below 255 are protected: they are neither
  /// changed nor used (the renderer marks what it already drew with its own coverage, such as
  /// anti-aliased lines, that way). On return every alpha is 255.
  void Apply(Image* image);

  /// Pixels changed by the last Apply (for tests and the benchmark's breakdown).
  std::size_t changed_pixels() const { return changed_; }

  /// Shaded surfaces change by a few levels between pixels; silhouettes and creases by tens.
  static constexpr int kDefaultThreshold = 24;

 private:
  void FindEdges(Image* image);
  void RowRuns(int width, int height);
  void ColumnRuns(int width, int height);
  void CleanRows(int first, int end);
  void AddWeight(std::size_t pixel, int direction, float weight);
  void Blend(Image* image);

  int threshold_;
  bool widest_vectors_;
  std::size_t changed_ = 0;
  std::vector<std::uint8_t> edges_;  // per pixel: kLeft | kTop | kProtected bits
  // Per pixel 4 x 8 bits: how much to take from the neighbour up, down, left, right.
  std::unique_ptr<std::uint32_t[]> weights_;
  std::size_t weights_size_ = 0;
  int width_ = 0;
  std::vector<std::uint8_t> row_clean_;    // rows of weights_ known to be zero
  std::vector<std::uint32_t> touched_;     // pixels with a weight, in the order first given one
  std::vector<std::uint8_t> blended_;      // new RGB of the touched pixels
  std::vector<int> column_start_;          // where the open vertical run of a column began
  std::vector<std::uint8_t> column_open_;  // 1 where a run is open (tested 8 at a time)
};

}  // namespace crashreel::render
