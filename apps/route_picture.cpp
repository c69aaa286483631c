#include "apps/route_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "apps/plot.hpp"

namespace mloco::apps {

namespace {

using world::TerrainClass;

Rgb classColour(TerrainClass c, bool known) {
  if (!known) return {0.55, 0.55, 0.55};
  switch (c) {
    case TerrainClass::Ground:
      return {0.86, 0.90, 0.78};
    case TerrainClass::Rough:
      return {0.72, 0.60, 0.42};
    case TerrainClass::Water:
      return {0.40, 0.62, 0.90};
    case TerrainClass::Obstacle:
      return {0.20, 0.20, 0.22};
    case TerrainClass::OutOfBounds:
      return {0.05, 0.05, 0.05};
  }
  return {1, 0, 1};
}

constexpr Rgb kBranch{0.45, 0.25, 0.08};
constexpr Rgb kStart{0.0, 0.7, 0.0};
constexpr Rgb kGoal{0.85, 0.0, 0.0};
constexpr Rgb kClosest{1.0, 0.55, 0.0};

// Terrain raster, one pixel per cell, shaded by elevation (row 0 of the image is the top of the map).
cairo_surface_t* terrainRaster(const world::EnvironmentMap& map) {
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
  if (!data) return raster;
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
      *p =
          (std::uint32_t(col.r * 255) << 16) | (std::uint32_t(col.g * 255) << 8) | std::uint32_t(col.b * 255);
    }
  cairo_surface_mark_dirty(raster);
  return raster;
}

}  // namespace

void writeRoutePicture(const world::EnvironmentMap& map, const planner::Route* route,
                       const std::vector<std::string>& mode_names, const RouteMarkers& markers,
                       const std::string& path) {
  const ImageFormat format = imageFormatFor(path);
  const int longest = std::max(map.sizeX(), map.sizeY());
  const double px = std::clamp(1400.0 / longest, 1e-3, 24.0);  // pixels per cell
  const int legend = 28;
  const double pw = map.sizeX() * px;
  const double ph = map.sizeY() * px;
  Canvas canvas(std::max(640, int(std::ceil(pw))), int(std::ceil(ph)) + legend, format);
  cairo_t* cr = canvas.cr();

  cairo_surface_t* raster = terrainRaster(map);
  cairo_save(cr);
  cairo_scale(cr, px, px);
  cairo_set_source_surface(cr, raster, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(raster);

  // World -> picture: x right, y up.
  const double ox = map.origin().x();
  const double oy = map.origin().y();
  const double s = px / map.resolution();
  auto X = [&](double x) { return (x - ox) * s; };
  auto Y = [&](double y) { return ph - (y - oy) * s; };
  const double line = std::max(1.5, std::min(6.0, 0.06 * s));
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, pw, ph);
  cairo_clip(cr);

  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);  // a wall runs half its thickness past each end
  for (const auto& w : map.walls()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, std::max(1.0, w.thickness * s));
    cairo_move_to(cr, X(w.from.x()), Y(w.from.y()));
    cairo_line_to(cr, X(w.to.x()), Y(w.to.y()));
    cairo_stroke(cr);
  }
  for (const auto& b : map.branches()) {
    const Eigen::Vector3d d = b.direction.normalized() * (0.5 * b.length);
    setColour(cr, kBranch);
    cairo_set_line_width(cr, std::max(2.0, 0.05 * s));
    cairo_move_to(cr, X(b.center.x() - d.x()), Y(b.center.y() - d.y()));
    cairo_line_to(cr, X(b.center.x() + d.x()), Y(b.center.y() + d.y()));
    cairo_stroke(cr);
  }
  auto colourOf = [&](const std::string& mode) {
    const auto it = std::find(mode_names.begin(), mode_names.end(), mode);
    return paletteColour(std::size_t(it - mode_names.begin()));
  };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const planner::Route* later : markers.replans) {
    if (!later) continue;
    for (const auto& seg : later->segments) {
      if (seg.waypoints.empty()) continue;
      const Rgb c = colourOf(seg.mode);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.55);
      cairo_set_line_width(cr, 0.5 * line);
      cairo_move_to(cr, X(seg.waypoints.front().x()), Y(seg.waypoints.front().y()));
      for (const auto& w : seg.waypoints) cairo_line_to(cr, X(w.x()), Y(w.y()));
      cairo_stroke(cr);
    }
  }
  if (route) {
    for (const auto& seg : route->segments) {
      if (seg.waypoints.empty()) continue;
      setColour(cr, colourOf(seg.mode));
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
  }
  if (markers.trace.size() > 1) {  // the executed COM track, dashed over the plan
    const double dash[] = {1.5 * line, 1.0 * line};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 0.5 * line);
    cairo_move_to(cr, X(markers.trace.front().x()), Y(markers.trace.front().y()));
    for (const auto& p : markers.trace) cairo_line_to(cr, X(p.x()), Y(p.y()));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  if (markers.closest) {
    cairo_arc(cr, X(markers.closest->x()), Y(markers.closest->y()), 2.8 * line, 0, 2 * M_PI);
    setColour(cr, kClosest);
    cairo_set_line_width(cr, 1.2 * line);
    cairo_stroke(cr);
  }
  setColour(cr, kStart);
  cairo_rectangle(cr, X(markers.start.x()) - 2.5 * line, Y(markers.start.y()) - 2.5 * line, 5 * line,
                  5 * line);
  cairo_fill(cr);
  setColour(cr, kGoal);
  cairo_arc(cr, X(markers.goal.x()), Y(markers.goal.y()), 2.8 * line, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_restore(cr);

  // Legend: terrain classes, branches, markers, then modes.
  double x = 8;
  const double y = ph + legend * 0.5;
  auto entry = [&](const Rgb& c, const std::string& text) {
    setColour(cr, c);
    cairo_rectangle(cr, x, y - 6, 12, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    drawText(cr, text, x + 16, y, 13, 0.0, 0.5);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, text.c_str(), &ext);
    x += 16 + ext.x_advance + 14;
  };
  for (int c = 0; c < world::kTerrainClassCount; ++c)
    entry(classColour(TerrainClass(c), true), world::terrainClassName(TerrainClass(c)));
  entry(kBranch, "branch");
  entry(kStart, "start");
  entry(kGoal, "goal");
  if (markers.closest) entry(kClosest, "closest reached");
  if (markers.trace.size() > 1) entry({0.1, 0.1, 0.1}, "executed");
  for (std::size_t i = 0; i < mode_names.size(); ++i) entry(paletteColour(i), mode_names[i]);
  canvas.save(path);
}

}  // namespace mloco::apps
