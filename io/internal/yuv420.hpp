#pragma once
// RGBA frames to the planar Y'CbCr 4:2:0 that x264 encodes, for the movie module
// (io/video_libav.cpp); in crashreel_io as well, so that the tests can hold it against swscale.

#include <cstdint>

namespace crashreel::internal {

struct Yuv420Planes {
  std::uint8_t* y;
  int y_stride;
  std::uint8_t* u;  // Cb
  int u_stride;
  std::uint8_t* v;  // Cr
  int v_stride;
};

/// Converts `width` x `height` RGBA pixels (rows `width * 4` bytes apart, alpha ignored, full
/// range) to BT.709 limited-range Y'CbCr 4:2:0, chroma sited as H.264's default (MPEG-2 "left":
/// cosited with the even columns, centred between the two rows). Width and height are even.
///
/// It is the conversion swscale makes with SWS_BICUBIC | SWS_FULL_CHR_H_INP | SWS_ACCURATE_RND
/// and that siting (the flags chosen for the encoder, io/video_libav.cpp): chroma computed at
/// every pixel, then filtered down by the Keys cubic (a = -0.6, swscale's default) stretched
/// twice, 5 taps across and 8 down, edges repeated; within one level of swscale's output
/// (tests/io/yuv420_test.cpp, pictures of 14 rows or more; smaller ones differ at their edges,
/// which swscale weighs differently when a filter is taller than the picture). With AVX2 a 720p
/// frame takes 0.52 ms against swscale's 1.26-2.6 ms. `widest_vectors` false runs the portable
/// integer code, which gives the same bytes and is the reference the vector code is tested
/// against, but is slower than swscale (5 ms at 720p).
void RgbaToYuv420Bt709(const std::uint8_t* rgba, int width, int height, const Yuv420Planes& out,
                       bool widest_vectors = true);

/// Whether this processor runs the vector code (AVX2); without it the encoder keeps swscale.
bool Yuv420VectorsAvailable();

}  // namespace crashreel::internal
