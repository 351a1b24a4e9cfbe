#include "render/internal/font.hpp"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <cstdlib>
#include <sstream>

#include "sim/kinematics/error.hpp"

namespace crashreel::render::internal {
namespace {

struct FontFile {
  std::string path;
  int index = 0;
};

[[noreturn]] void Fail(const std::string& message) { throw Error("overlay font: " + message); }

std::string FreeTypeError(FT_Error e) {
  // Debian builds FreeType without FT_CONFIG_OPTION_ERROR_STRINGS, so FT_Error_String is null.
  std::ostringstream s;
  if (const char* text = FT_Error_String(e)) s << text << ", ";
  s << "FreeType error 0x" << std::hex << e;
  return s.str();
}

// The file fontconfig picks for a pattern. fontconfig always answers with its closest match,
// which may be any installed font; a different family is refused so text looks alike
// everywhere (and golden images stay valid).
FontFile FindFont(const std::string& pattern) {
  if (!FcInit()) Fail("fontconfig could not be initialised (looked for '" + pattern + "')");
  FcPattern* query = FcNameParse(reinterpret_cast<const FcChar8*>(pattern.c_str()));
  if (!query) Fail("'" + pattern + "' is not a fontconfig pattern");
  std::string wanted;
  if (FcChar8* family = nullptr; FcPatternGetString(query, FC_FAMILY, 0, &family) == FcResultMatch)
    wanted = reinterpret_cast<const char*>(family);
  FcConfigSubstitute(nullptr, query, FcMatchPattern);
  FcDefaultSubstitute(query);
  FcResult result = FcResultNoMatch;
  FcPattern* match = FcFontMatch(nullptr, query, &result);
  FcPatternDestroy(query);
  if (!match)
    Fail("fontconfig found no font at all for '" + pattern + "' (install fonts-dejavu-core)");

  FontFile found;
  std::string closest;
  bool family_ok = wanted.empty();
  FcChar8* value = nullptr;
  for (int i = 0; FcPatternGetString(match, FC_FAMILY, i, &value) == FcResultMatch; ++i) {
    if (i == 0) closest = reinterpret_cast<const char*>(value);
    if (FcStrCmpIgnoreCase(value, reinterpret_cast<const FcChar8*>(wanted.c_str())) == 0)
      family_ok = true;
  }
  if (FcPatternGetString(match, FC_FILE, 0, &value) == FcResultMatch)
    found.path = reinterpret_cast<const char*>(value);
  FcPatternGetInteger(match, FC_INDEX, 0, &found.index);
  FcPatternDestroy(match);
  if (!family_ok) {
    Fail("fontconfig has no font of family '" + wanted + "' for '" + pattern +
         "' (its closest match is '" + closest + "', " + found.path +
         "); install fonts-dejavu-core or name an installed family (fc-list : family)");
  }
  if (found.path.empty()) Fail("fontconfig matched '" + pattern + "' to a font without a file");
  return found;
}

}  // namespace

Font::Font(const std::string& font, int pixel_size) {
  FontFile found;
  if (font.find('/') != std::string::npos)
    found.path = font;
  else
    found = FindFont(font);
  file_ = found.path;

  if (FT_Error e = FT_Init_FreeType(&library_); e)
    Fail("FreeType could not be initialised (" + FreeTypeError(e) + ")");
  if (FT_Error e = FT_New_Face(library_, file_.c_str(), found.index, &face_); e) {
    face_ = nullptr;
    FT_Done_FreeType(library_);
    Fail("cannot open '" + file_ + "' as a font (" + FreeTypeError(e) + ")");
  }
  auto unusable = [&](const std::string& why) {
    FT_Done_Face(face_);
    FT_Done_FreeType(library_);
    Fail("'" + file_ + "' " + why);
  };
  if (!FT_IS_SCALABLE(face_)) unusable("is not a scalable (outline) font");
  if (FT_Select_Charmap(face_, FT_ENCODING_UNICODE) != 0) unusable("has no Unicode character map");
  if (FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(pixel_size)) != 0)
    unusable("cannot be scaled to " + std::to_string(pixel_size) + " px");
  if (FT_Get_Char_Index(face_, '0') == 0) unusable("has no digits");
  kerning_ = FT_HAS_KERNING(face_);
  // Scalable faces' size metrics are already rounded to whole pixels (26.6 values).
  const FT_Size_Metrics& m = face_->size->metrics;
  ascender_ = static_cast<int>((m.ascender + 63) >> 6);
  descender_ = static_cast<int>((-m.descender + 63) >> 6);
  line_height_ = static_cast<int>((m.height + 32) >> 6);
}

Font::~Font() {
  FT_Done_Face(face_);
  FT_Done_FreeType(library_);
}

const Glyph& Font::Get(char32_t code) {
  if (auto it = cache_.find(code); it != cache_.end()) return it->second;
  Glyph& g = cache_[code];
  g.index = FT_Get_Char_Index(face_, code);  // 0, the .notdef box, when the font lacks it
  // Light hinting: vertical only, keeps glyph shapes and spacing close to the design.
  if (FT_Load_Glyph(face_, g.index, FT_LOAD_TARGET_LIGHT) != 0 ||
      FT_Render_Glyph(face_->glyph, FT_RENDER_MODE_NORMAL) != 0) {
    return g;  // a broken glyph draws as nothing rather than failing a whole render
  }
  const FT_GlyphSlot slot = face_->glyph;
  const FT_Bitmap& bitmap = slot->bitmap;
  g.advance = slot->advance.x;
  if (bitmap.pixel_mode != FT_PIXEL_MODE_GRAY) return g;
  g.left = slot->bitmap_left;
  g.top = slot->bitmap_top;
  g.width = static_cast<int>(bitmap.width);
  g.height = static_cast<int>(bitmap.rows);
  g.coverage.resize(static_cast<std::size_t>(g.width) * g.height);
  // A negative pitch stores the rows bottom up.
  const int pitch = bitmap.pitch;
  for (int y = 0; y < g.height; ++y) {
    const unsigned char* row =
        bitmap.buffer + (pitch >= 0 ? y * pitch : (g.height - 1 - y) * -pitch);
    std::copy(row, row + g.width, g.coverage.begin() + static_cast<std::ptrdiff_t>(y) * g.width);
  }
  return g;
}

long Font::Kerning(unsigned left, unsigned right) const {
  if (!kerning_ || left == 0 || right == 0) return 0;
  FT_Vector delta{0, 0};
  if (FT_Get_Kerning(face_, left, right, FT_KERNING_DEFAULT, &delta) != 0) return 0;
  return delta.x;
}

}  // namespace crashreel::render::internal
