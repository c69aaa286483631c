#include "planner/route_picture.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"

namespace mloco::planner {

namespace {

using world::TerrainClass;

struct Rgb {
  double r, g, b;
};

Rgb classColour(TerrainClass c, bool known) {
  if (!known) return {0.55, 0.55, 0.55};
  switch (c) {
    case TerrainClass::Ground: return {0.86, 0.90, 0.78};
    case TerrainClass::Rough: return {0.72, 0.60, 0.42};
    case TerrainClass::Water: return {0.40, 0.62, 0.90};
    case TerrainClass::Obstacle: return {0.20, 0.20, 0.22};
    case TerrainClass::OutOfBounds: return {0.05, 0.05, 0.05};
  }
  return {1, 0, 1};
}

Rgb modeColour(int i) {
  static const std::array<Rgb, 6> palette{{{0.10, 0.35, 0.85}, {0.90, 0.45, 0.05}, {0.05, 0.60, 0.25},
                                           {0.70, 0.15, 0.70}, {0.85, 0.10, 0.15}, {0.10, 0.65, 0.70}}};
  return palette[std::size_t(i) % palette.size()];
}

}  // namespace

void writeRoutePicture(const world::EnvironmentMap& map, const Route* route,
                       const std::vector<std::string>& mode_names, const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw core::InputError(path, "", "unknown picture format: expected a '.png' or '.svg' file name");
  const int longest = std::max(map.sizeX(), map.sizeY());
  const double px = std::clamp(1400.0 / longest, 0.5, 24.0);  // pixels per cell
  const int legend = 28;
  const int width = int(std::ceil(map.sizeX() * px));
  const int height = int(std::ceil(map.sizeY() * px)) + legend;

  // Terrain raster, one pixel per cell, shaded by elevation.
  cairo_surface_t* raster = cairo_image_surface_create(CAIRO_FORMAT_RGB24, map.sizeX(), map.sizeY());
  const auto& elevation = map.layer(world::layers::kElevation);
  float lo = INFINITY, hi = -INFINITY;
  for (float e : elevation)
    if (!std::isnan(e)) {
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
  cairo_surface_flush(raster);
  unsigned char* data = cairo_image_surface_get_data(raster);
  const int stride = cairo_image_surface_get_stride(raster);
  for (int iy = 0; iy < map.sizeY(); ++iy)
    for (int ix = 0; ix < map.sizeX(); ++ix) {
      bool known = true;
      const TerrainClass c = map.terrainClass(ix, iy, &known);
      Rgb col = classColour(c, known);
      const float e = elevation[map.linear(ix, iy)];
      if (known && hi > lo && !std::isnan(e)) {
        const double shade = 0.85 + 0.3 * (double(e - lo) / (hi - lo));
        col = {std::min(1.0, col.r * shade), std::min(1.0, col.g * shade), std::min(1.0, col.b * shade)};
      }
      auto* p = reinterpret_cast<std::uint32_t*>(data + std::size_t(map.sizeY() - 1 - iy) * stride) + ix;
      *p = (std::uint32_t(col.r * 255) << 16) | (std::uint32_t(col.g * 255) << 8) | std::uint32_t(col.b * 255);
    }
  cairo_surface_mark_dirty(raster);

  cairo_surface_t* surface = ext == ".png" ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)
                                           : cairo_svg_surface_create(path.c_str(), width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_save(cr);
  cairo_scale(cr, px, px);
  cairo_set_source_surface(cr, raster, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);

  // World -> picture: x right, y up.
  const double ox = map.origin().x();
  const double oy = map.origin().y();
  const double s = px / map.resolution();
  const double ph = map.sizeY() * px;
  auto X = [&](double x) { return (x - ox) * s; };
  auto Y = [&](double y) { return ph - (y - oy) * s; };
  const double line = std::max(1.5, std::min(6.0, 0.06 * s));
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, map.sizeX() * px, ph);
  cairo_clip(cr);

  for (const auto& w : map.walls()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, std::max(1.0, w.thickness * s));
    cairo_move_to(cr, X(w.from.x()), Y(w.from.y()));
    cairo_line_to(cr, X(w.to.x()), Y(w.to.y()));
    cairo_stroke(cr);
  }
  for (const auto& b : map.branches()) {
    const Eigen::Vector3d d = b.direction.normalized() * (0.5 * b.length);
    cairo_set_source_rgb(cr, 0.45, 0.25, 0.08);
    cairo_set_line_width(cr, std::max(2.0, 0.05 * s));
    cairo_move_to(cr, X(b.center.x() - d.x()), Y(b.center.y() - d.y()));
    cairo_line_to(cr, X(b.center.x() + d.x()), Y(b.center.y() + d.y()));
    cairo_stroke(cr);
  }
  auto colourOf = [&](const std::string& mode) {
    const auto it = std::find(mode_names.begin(), mode_names.end(), mode);
    return modeColour(int(it - mode_names.begin()));
  };
  if (route) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (const auto& seg : route->segments) {
      if (seg.waypoints.empty()) continue;
      const Rgb c = colourOf(seg.mode);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_set_line_width(cr, line);
      cairo_move_to(cr, X(seg.waypoints.front().x()), Y(seg.waypoints.front().y()));
      for (const auto& w : seg.waypoints) cairo_line_to(cr, X(w.x()), Y(w.y()));
      cairo_stroke(cr);
    }
    for (const auto& t : route->transitions) {
      cairo_arc(cr, X(t.where.x()), Y(t.where.y()), 2.2 * line, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 0.6 * line);
      cairo_stroke(cr);
    }
    if (!route->segments.empty() && !route->segments.front().waypoints.empty()) {
      const auto& a = route->segments.front().waypoints.front();
      const auto& b = route->segments.back().waypoints.back();
      cairo_set_source_rgb(cr, 0.0, 0.7, 0.0);
      cairo_rectangle(cr, X(a.x()) - 2.5 * line, Y(a.y()) - 2.5 * line, 5 * line, 5 * line);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.85, 0.0, 0.0);
      cairo_arc(cr, X(b.x()), Y(b.y()), 2.8 * line, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }

  cairo_restore(cr);

  // Legend: terrain classes, then modes.
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  double x = 8;
  const double y = ph + legend * 0.5;
  auto entry = [&](const Rgb& c, const std::string& text) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x, y - 6, 12, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + 16, y + 5);
    cairo_show_text(cr, text.c_str());
    cairo_text_extents_t ext_text;
    cairo_text_extents(cr, text.c_str(), &ext_text);
    x += 16 + ext_text.x_advance + 14;
  };
  for (int c = 0; c < world::kTerrainClassCount; ++c)
    entry(classColour(TerrainClass(c), true), world::terrainClassName(TerrainClass(c)));
  entry({0.45, 0.25, 0.08}, "branch");
  for (std::size_t i = 0; i < mode_names.size(); ++i) entry(modeColour(int(i)), mode_names[i]);

  cairo_destroy(cr);
  cairo_surface_flush(surface);
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (ext == ".png") st = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_finish(surface);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  cairo_surface_destroy(raster);
  if (st != CAIRO_STATUS_SUCCESS)
    throw core::InputError(path, "", std::string("cannot write the picture: ") + cairo_status_to_string(st),
                           core::ExitCode::MissingFile);
}

}  // namespace mloco::planner
