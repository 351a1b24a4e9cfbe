#pragma once
// FreeType face found through fontconfig, with a cache of rasterised glyphs. Internal to
// render/: only font.cpp includes the FreeType and fontconfig headers.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

struct FT_LibraryRec_;
struct FT_FaceRec_;

namespace crashreel::render::internal {

/// One rasterised glyph: 8-bit coverage, rows top to bottom, placed relative to the pen on the
/// baseline (left = bearing to the right, top = rise above the baseline).
struct Glyph {
  unsigned index = 0;  ///< glyph index in the face, for kerning
  int left = 0, top = 0, width = 0, height = 0;
  long advance = 0;  ///< 26.6 fixed point pixels
  std::vector<std::uint8_t> coverage;
};

class Font {
 public:
  /// `font` is a fontconfig pattern or (containing '/') a font file. Throws crashreel::Error
  /// when nothing usable is found.
  Font(const std::string& font, int pixel_size);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// The glyph for a code point (the font's .notdef glyph if it has none), cached.
  const Glyph& Get(char32_t code);
  /// Horizontal kerning between two glyph indices, 26.6 pixels (0 if the font has no kerning).
  long Kerning(unsigned left, unsigned right) const;

  int ascender() const { return ascender_; }    ///< pixels above the baseline
  int descender() const { return descender_; }  ///< pixels below the baseline (positive)
  int line_height() const { return line_height_; }
  const std::string& file() const { return file_; }

 private:
  FT_LibraryRec_* library_ = nullptr;
  FT_FaceRec_* face_ = nullptr;
  bool kerning_ = false;
  int ascender_ = 0, descender_ = 0, line_height_ = 0;
  std::string file_;
  std::unordered_map<char32_t, Glyph> cache_;
};

}  // namespace crashreel::render::internal
