#include "render/contact_sheet.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/kinematics/error.hpp"

namespace crashreel::render {

Image ContactSheet(const std::vector<SheetTile>& tiles, const SheetStyle& style) {
  CRASHREEL_ASSERT(style.columns > 0 && style.tile_width > 0 && style.picture_height > 0);
  std::size_t label_lines = 1;
  for (const SheetTile& t : tiles) label_lines = std::max(label_lines, t.lines.size());
  const int line = static_cast<int>(std::ceil(style.font * 1.3));
  const int tile_h = style.picture_height + static_cast<int>(label_lines) * line + style.margin;
  const int n = std::max<int>(1, static_cast<int>(tiles.size()));
  const int columns = std::min(style.columns, n);
  const int rows = (n + columns - 1) / columns;
  const int width = style.margin + columns * (style.tile_width + style.margin);
  const int height = style.margin + rows * (tile_h + style.margin);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.font);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const SheetTile& t = tiles[i];
    const int x = style.margin + static_cast<int>(i % static_cast<std::size_t>(columns)) *
                                     (style.tile_width + style.margin);
    const int y = style.margin +
                  static_cast<int>(i / static_cast<std::size_t>(columns)) * (tile_h + style.margin);
    if (t.image && t.image->width > 0 && t.image->height > 0) {
      // The picture as a Cairo surface (RGB24: 0x00RRGGBB words), scaled into the tile.
      cairo_surface_t* picture =
          cairo_image_surface_create(CAIRO_FORMAT_RGB24, t.image->width, t.image->height);
      cairo_surface_flush(picture);
      unsigned char* data = cairo_image_surface_get_data(picture);
      const int stride = cairo_image_surface_get_stride(picture);
      for (int py = 0; py < t.image->height; ++py) {
        auto* row =
            reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(py) * stride);
        for (int px = 0; px < t.image->width; ++px) {
          const std::uint8_t* p = t.image->Pixel(px, py);
          row[px] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
        }
      }
      cairo_surface_mark_dirty(picture);
      const double scale = std::min(static_cast<double>(style.tile_width) / t.image->width,
                                    static_cast<double>(style.picture_height) / t.image->height);
      const double dx = x + (style.tile_width - scale * t.image->width) / 2;
      const double dy = y + (style.picture_height - scale * t.image->height) / 2;
      cairo_save(cr);
      cairo_translate(cr, dx, dy);
      cairo_scale(cr, scale, scale);
      cairo_set_source_surface(cr, picture, 0, 0);
      cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
      cairo_paint(cr);
      cairo_restore(cr);
      cairo_surface_destroy(picture);
    } else {
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.87);
      cairo_rectangle(cr, x, y, style.tile_width, style.picture_height);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.12, 0.12, 0.14);
    for (std::size_t k = 0; k < t.lines.size(); ++k) {
      cairo_move_to(cr, x + 2,
                    y + style.picture_height + static_cast<double>(k + 1) * line - 0.25 * line);
      cairo_show_text(cr, t.lines[k].c_str());
    }
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  Image out(width, height);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int py = 0; py < height; ++py) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(py) * stride);
    for (int px = 0; px < width; ++px) {
      std::uint8_t* p = out.Pixel(px, py);
      p[0] = static_cast<std::uint8_t>(row[px] >> 16);
      p[1] = static_cast<std::uint8_t>(row[px] >> 8);
      p[2] = static_cast<std::uint8_t>(row[px]);
      p[3] = 255;
    }
  }
  cairo_surface_destroy(surface);
  return out;
}

}  // namespace crashreel::render
