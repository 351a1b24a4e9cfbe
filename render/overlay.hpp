#pragma once
/// @file
/// Text overlays (time stamp, title) composited on the CPU into a read-back RGBA frame, so they
/// need no GL and look the same whatever drew the frame. Glyphs come from FreeType, the font
/// from fontconfig (Debian: fonts-dejavu-core); neither appears in this header.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::render {

/// Where a text block sits: a corner or the middle of the top or bottom edge, inside a margin.
enum class TextAnchor { kTopLeft, kTopCenter, kTopRight, kBottomLeft, kBottomCenter, kBottomRight };

/// UTF-8 text; '\n' breaks lines. Items sharing an anchor are stacked into one block, read top
/// to bottom in the order given (so at a bottom anchor the last item is nearest the edge).
struct TextItem {
  std::string text;
  TextAnchor anchor = TextAnchor::kTopLeft;
};

struct TextStyle {
  /// A translucent box of the background colour behind each block, so the text stays
  /// readable where geometry lies behind it (invisible over the plain background).
  bool box = true;
  /// A fontconfig pattern ("DejaVu Sans", "DejaVu Sans:bold") or, if it contains '/', a font
  /// file. A pattern must match its family: fontconfig's fallback to some other installed font
  /// is refused so that frames look the same on every machine.
  std::string font = "DejaVu Sans";
};

/// Draws text anti-aliased and alpha-blended onto frames of one height. The font's pixel size
/// is max(13, round(height / 24)) (15 px at 640x360, 30 at 1280x720, 90 at 3840x2160); the
/// margin from the image edges is half of that and the box pads the text by a quarter. The
/// text is black on backgrounds whose luminance is above 0.18 and white below (whichever
/// contrasts more, in WCAG terms). Nothing outside the margins is ever written.
///
/// Rasterised glyphs are cached, so after the first frames Draw costs only the blending. Draw
/// fills that cache, so it is not thread-safe: use one TextOverlay per thread.
class TextOverlay {
 public:
  /// `background` is the frame's clear colour as in Style (pixel value / 255, sRGB). Throws
  /// crashreel::Error if no usable font is found; the message names the pattern or file.
  TextOverlay(int image_height, Eigen::Vector3f background, const TextStyle& style = {});
  ~TextOverlay();
  TextOverlay(const TextOverlay&) = delete;
  TextOverlay& operator=(const TextOverlay&) = delete;

  /// Blends the items onto `image` (any size; the font size is the one chosen at construction).
  /// Empty or blank items draw nothing.
  void Draw(const std::vector<TextItem>& items, Image* image) const;

  int PixelSize() const;  ///< the font's em size in pixels
  int Margin() const;     ///< pixels between the image edges and anything drawn
  std::string FontFile() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// nullopt if `format` is a valid time-stamp format: printf-like with exactly one floating
/// conversion (%f %F %e %E %g %G with optional flags "-+ #0", a width and a precision of at
/// most two digits each, and an optional no-op 'l') and %% for a literal percent sign.
/// Otherwise a message saying what is wrong (no conversion, two, %s/%d/%n, '*' widths,
/// unterminated %...), without file or key: the caller adds those.
std::optional<std::string> CheckTimeFormat(const std::string& format);

/// Formats t_seconds * unit_scale (1 for "s", 1000 for "ms") with a format CheckTimeFormat
/// accepted (asserted). A value that rounds to zero prints as zero, never "-0.000".
std::string FormatTime(const std::string& format, double t_seconds, double unit_scale = 1.0);

}  // namespace crashreel::render
