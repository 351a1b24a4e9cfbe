#include "render/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "render/internal/font.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::render {
namespace {

constexpr std::array<TextAnchor, 6> kAnchors = {
    TextAnchor::kTopLeft,    TextAnchor::kTopCenter,    TextAnchor::kTopRight,
    TextAnchor::kBottomLeft, TextAnchor::kBottomCenter, TextAnchor::kBottomRight};
constexpr int kBoxAlpha = 153;  // 60 %: hides geometry enough for contrast, still shows it
constexpr int kMinPixelSize = 13;

// Decodes UTF-8; malformed, overlong or surrogate sequences become U+FFFD.
void DecodeUtf8(std::string_view s, std::vector<char32_t>* out) {
  out->clear();
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t code = 0;
    char32_t min = 0;
    if (b < 0x80) {
      code = b;
    } else if ((b & 0xE0) == 0xC0) {
      extra = 1, code = b & 0x1Fu, min = 0x80;
    } else if ((b & 0xF0) == 0xE0) {
      extra = 2, code = b & 0x0Fu, min = 0x800;
    } else if ((b & 0xF8) == 0xF0) {
      extra = 3, code = b & 0x07u, min = 0x10000;
    } else {
      out->push_back(0xFFFD);
      ++i;
      continue;
    }
    ++i;
    bool ok = true;
    for (int k = 0; k < extra; ++k, ++i) {
      if (i >= s.size() || (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      code = (code << 6) | (static_cast<unsigned char>(s[i]) & 0x3Fu);
    }
    if (!ok || code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) code = 0xFFFD;
    out->push_back(code);
  }
}

bool Blank(std::string_view s) { return s.find_first_not_of(" \t\r\n") == std::string_view::npos; }

double SrgbToLinear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

std::uint8_t ToByte(float c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

// (src * a + dst * (255 - a)) / 255, rounded.
inline std::uint8_t Mix(int src, int dst, int a) {
  return static_cast<std::uint8_t>((src * a + dst * (255 - a) + 127) / 255);
}

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half open
};

Rect Intersect(const Rect& a, const Rect& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

struct Placed {
  const internal::Glyph* glyph;
  int x;  // pen position in pixels from the line's start
};

struct Line {
  std::vector<Placed> glyphs;
  int width = 0;  // from advances and kerning, not ink: digits are tabular, so a time stamp
                  // keeps its width and does not jitter from frame to frame
};

}  // namespace

struct TextOverlay::Impl {
  mutable internal::Font font;
  int pixel_size;
  int margin;
  int pad;
  std::array<std::uint8_t, 3> text;
  std::array<std::uint8_t, 3> box;
  bool draw_box;
  // Scratch reused by Draw, so a frame allocates nothing once warmed up.
  mutable std::vector<char32_t> codes;
  mutable std::vector<Line> lines;

  Impl(const TextStyle& style, int size, const Eigen::Vector3f& background)
      : font(style.font, size),
        pixel_size(size),
        margin(static_cast<int>(std::lround(size * 0.5))),
        pad(static_cast<int>(std::lround(size * 0.25))),
        box{ToByte(background.x()), ToByte(background.y()), ToByte(background.z())},
        draw_box(style.box) {
    // WCAG contrast ratios against black and white text; take the larger.
    const double l = 0.2126 * SrgbToLinear(background.x()) + 0.7152 * SrgbToLinear(background.y()) +
                     0.0722 * SrgbToLinear(background.z());
    const bool dark_text = (l + 0.05) / 0.05 >= 1.05 / (l + 0.05);
    const std::uint8_t v = dark_text ? 0 : 255;
    text = {v, v, v};
  }

  void LayOut(std::string_view s, Line* line) const {
    DecodeUtf8(s, &codes);
    line->glyphs.clear();
    long pen = 0;  // 26.6
    unsigned previous = 0;
    for (char32_t c : codes) {
      if (c == '\t') c = ' ';
      if (c < 0x20 || c == 0x7F) continue;  // control characters have no place in a stamp
      const internal::Glyph& g = font.Get(c);
      pen += font.Kerning(previous, g.index);
      line->glyphs.push_back({&g, static_cast<int>((pen + 32) >> 6)});
      pen += g.advance;
      previous = g.index;
    }
    line->width = static_cast<int>((pen + 32) >> 6);
  }

  void FillBox(const Rect& r, Image* image) const {
    for (int y = r.y0; y < r.y1; ++y) {
      std::uint8_t* p = image->Pixel(r.x0, y);
      for (int x = r.x0; x < r.x1; ++x, p += 4) {
        for (int k = 0; k < 3; ++k) p[k] = Mix(box[k], p[k], kBoxAlpha);
        p[3] = Mix(255, p[3], kBoxAlpha);
      }
    }
  }

  void DrawGlyph(const internal::Glyph& g, int pen_x, int baseline, const Rect& clip,
                 Image* image) const {
    const int gx = pen_x + g.left, gy = baseline - g.top;
    const Rect r = Intersect({gx, gy, gx + g.width, gy + g.height}, clip);
    for (int y = r.y0; y < r.y1; ++y) {
      const std::uint8_t* c =
          g.coverage.data() + static_cast<std::size_t>(y - gy) * g.width + (r.x0 - gx);
      std::uint8_t* p = image->Pixel(r.x0, y);
      for (int x = r.x0; x < r.x1; ++x, ++c, p += 4) {
        const int a = *c;
        if (a == 0) continue;
        for (int k = 0; k < 3; ++k) p[k] = Mix(text[k], p[k], a);
        p[3] = Mix(255, p[3], a);
      }
    }
  }
};

TextOverlay::TextOverlay(int image_height, Eigen::Vector3f background, const TextStyle& style) {
  CRASHREEL_ASSERT(image_height > 0);
  const int size = std::max(kMinPixelSize, static_cast<int>(std::lround(image_height / 24.0)));
  impl_ = std::make_unique<Impl>(style, size, background);
}

TextOverlay::~TextOverlay() = default;

int TextOverlay::PixelSize() const { return impl_->pixel_size; }
int TextOverlay::Margin() const { return impl_->margin; }
std::string TextOverlay::FontFile() const { return impl_->font.file(); }

void TextOverlay::Draw(const std::vector<TextItem>& items, Image* image) const {
  CRASHREEL_ASSERT(image != nullptr);
  CRASHREEL_ASSERT(image->width >= 0 && image->height >= 0 &&
                   image->rgba.size() == static_cast<std::size_t>(image->width) *
                                             static_cast<std::size_t>(image->height) * 4);
  const Impl& m = *impl_;
  const Rect clip{m.margin, m.margin, image->width - m.margin, image->height - m.margin};
  if (clip.x1 <= clip.x0 || clip.y1 <= clip.y0) return;
  const internal::Font& font = m.font;

  for (TextAnchor anchor : kAnchors) {
    std::size_t n = 0;
    for (const TextItem& item : items) {
      if (item.anchor != anchor || Blank(item.text)) continue;
      std::string_view rest = item.text;
      while (true) {
        const std::size_t end = rest.find('\n');
        if (m.lines.size() <= n) m.lines.resize(n + 1);
        m.LayOut(rest.substr(0, end), &m.lines[n++]);
        if (end == std::string_view::npos) break;
        rest.remove_prefix(end + 1);
      }
    }
    if (n == 0) continue;

    int block_width = 0;
    for (std::size_t i = 0; i < n; ++i) block_width = std::max(block_width, m.lines[i].width);
    const int box_w = block_width + 2 * m.pad;
    const int box_h = font.ascender() + font.descender() +
                      static_cast<int>(n - 1) * font.line_height() + 2 * m.pad;
    const bool top = anchor == TextAnchor::kTopLeft || anchor == TextAnchor::kTopCenter ||
                     anchor == TextAnchor::kTopRight;
    const bool left = anchor == TextAnchor::kTopLeft || anchor == TextAnchor::kBottomLeft;
    const bool right = anchor == TextAnchor::kTopRight || anchor == TextAnchor::kBottomRight;
    const int box_x = left    ? m.margin
                      : right ? image->width - m.margin - box_w
                              : (image->width - box_w) / 2;
    const int box_y = top ? m.margin : image->height - m.margin - box_h;
    const Rect box = Intersect({box_x, box_y, box_x + box_w, box_y + box_h}, clip);

    if (m.draw_box && box.x1 > box.x0 && box.y1 > box.y0) m.FillBox(box, image);
    for (std::size_t i = 0; i < n; ++i) {
      const Line& line = m.lines[i];
      const int spare = block_width - line.width;
      const int x = box_x + m.pad + (left ? 0 : right ? spare : spare / 2);
      const int baseline =
          box_y + m.pad + font.ascender() + static_cast<int>(i) * font.line_height();
      for (const Placed& g : line.glyphs) m.DrawGlyph(*g.glyph, x + g.x, baseline, clip, image);
    }
  }
}

// ---- time stamp format ----------------------------------------------------------------------

namespace {

std::string Quote(std::string_view s) { return "'" + std::string(s) + "'"; }

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// snprintf with a format CheckTimeFormat accepted: one double conversion, nothing else.
std::string FormatChecked(const std::string& format, double value) {
  const int n = std::snprintf(nullptr, 0, format.c_str(), value);
  CRASHREEL_ASSERT(n >= 0);
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), format.c_str(), value);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

}  // namespace

std::optional<std::string> CheckTimeFormat(const std::string& format) {
  constexpr std::string_view kUse = "use %f, %e or %g, e.g. \"t = %.3f s\"";
  if (format.find('\0') != std::string::npos) return "contains a NUL byte";
  std::string first;
  const std::size_t size = format.size();
  for (std::size_t i = 0; i < size; ++i) {
    if (format[i] != '%') continue;
    const std::size_t start = i++;
    if (i < size && format[i] == '%') continue;
    auto spec = [&] { return Quote(format.substr(start, std::min(i + 1, size) - start)); };
    while (i < size && std::string_view("-+ #0").find(format[i]) != std::string_view::npos) ++i;
    // A width or a precision: at most two digits, never '*' or a positional '$'.
    auto number = [&](const char* what) -> std::optional<std::string> {
      const std::size_t digits = i;
      while (i < size && IsDigit(format[i])) ++i;
      if (i < size && format[i] == '*')
        return spec() + ": '*' widths and precisions are not allowed; write the number, e.g. %8.3f";
      if (i < size && format[i] == '$')
        return spec() + ": positional arguments are not allowed; " + std::string(kUse);
      if (i - digits > 2) {
        return Quote(format.substr(start, i - start)) + ": the " + what + " " +
               format.substr(digits, i - digits) + " is larger than 99";
      }
      return std::nullopt;
    };
    if (auto error = number("width")) return error;
    if (i < size && format[i] == '.') {
      ++i;
      if (auto error = number("precision")) return error;
    }
    if (i < size && format[i] == 'l') ++i;  // C99: no effect on f, e, g
    if (i < size && std::string_view("hlLjztq").find(format[i]) != std::string_view::npos)
      return spec() + ": length modifiers are not allowed (the time is a double); " +
             std::string(kUse);
    if (i >= size) {
      return "ends inside the conversion " + Quote(format.substr(start)) +
             "; write %% for a literal percent sign";
    }
    if (std::string_view("fFeEgG").find(format[i]) == std::string_view::npos) {
      return spec() + " cannot format the time (a number of seconds); " + std::string(kUse) +
             " (and %% for a literal percent sign)";
    }
    if (!first.empty()) {
      return "has more than one conversion (" + first + ", then " + spec() +
             "); it takes exactly one, for the time (write %% for a literal percent sign)";
    }
    first = spec();
  }
  if (first.empty()) return "has no conversion for the time; " + std::string(kUse);
  return std::nullopt;
}

std::string FormatTime(const std::string& format, double t_seconds, double unit_scale) {
  CRASHREEL_ASSERT(!CheckTimeFormat(format).has_value());
  const double value = t_seconds * unit_scale;
  // A tiny negative time (or -0) that rounds to zero would print "-0.000".
  if (std::signbit(value)) {
    const std::string zero = FormatChecked(format, 0.0);
    if (FormatChecked(format, -value) == zero) return zero;
  }
  return FormatChecked(format, value);
}

}  // namespace crashreel::render
