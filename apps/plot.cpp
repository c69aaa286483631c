#include "apps/plot.hpp"

#include <cairo-svg.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "world/recording.hpp"

namespace mloco::apps {
namespace {

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0"
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace

ImageFormat imageFormatFor(const std::string& path) {
  const std::string l = lower(path);
  if (endsWith(l, ".png")) return ImageFormat::Png;
  if (endsWith(l, ".svg")) return ImageFormat::Svg;
  throw core::InputError(path, "", "unknown picture format: the name must end in .png or .svg",
                         core::ExitCode::Usage);
}

Rgb paletteColour(std::size_t i) {
  static const std::array<Rgb, 8> palette{{{0.00, 0.45, 0.70},
                                           {0.84, 0.37, 0.00},
                                           {0.00, 0.62, 0.45},
                                           {0.80, 0.47, 0.65},
                                           {0.34, 0.71, 0.91},
                                           {0.90, 0.62, 0.00},
                                           {0.35, 0.35, 0.35},
                                           {0.60, 0.10, 0.10}}};
  return palette[i % palette.size()];
}

void setColour(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void drawText(cairo_t* cr, const std::string& text, double x, double y, double size, double align_x,
              double align_y, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  // Vertical anchoring by the cap height, so that the labels of one row line up whatever their letters.
  const double cap = 0.72 * size;
  cairo_move_to(cr, x - align_x * te.x_advance, y + (1.0 - align_y) * cap);
  cairo_show_text(cr, text.c_str());
}

Range extent(const std::vector<double>& values, double margin) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo < 1e-9) {
    const double pad = std::max(std::abs(lo) * 0.1, 0.5);
    return {lo - pad, hi + pad};
  }
  const double pad = (hi - lo) * margin;
  return {lo - pad, hi + pad};
}

std::vector<double> niceTicks(double min, double max, int target) {
  std::vector<double> ticks;
  if (!(max > min) || !std::isfinite(min) || !std::isfinite(max)) return ticks;
  const double raw = (max - min) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  for (double v = std::ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) ticks.push_back(v);
  return ticks;
}

// ---- Canvas --------------------------------------------------------------------------------------
Canvas::Canvas(int width, int height, ImageFormat format) : width_(width), height_(height), format_(format) {
  if (format_ == ImageFormat::Png)
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  else
    surface_ = cairo_svg_surface_create_for_stream(appendToString, &svg_bytes_, width, height);
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

std::string Canvas::finish() {
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS)
    throw core::Error(core::ExitCode::Internal,
                      std::string("cairo: ") + cairo_status_to_string(cairo_status(cr_)));
  cairo_destroy(cr_);
  cr_ = nullptr;
  std::string bytes;
  if (format_ == ImageFormat::Png) {
    cairo_surface_flush(surface_);
    const cairo_status_t status = cairo_surface_write_to_png_stream(surface_, appendToString, &bytes);
    if (status != CAIRO_STATUS_SUCCESS)
      throw core::Error(core::ExitCode::Internal,
                        std::string("cairo png: ") + cairo_status_to_string(status));
  } else {
    cairo_surface_finish(surface_);
    bytes.swap(svg_bytes_);
  }
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  return bytes;
}

void Canvas::save(const std::string& path) {
  core::writeOutputFile(path, finish());
}

// ---- Axes ----------------------------------------------------------------------------------------
Axes::Axes(Canvas& canvas, const AxesSpec& spec, double left, double top, double width, double height)
    : canvas_(canvas), x_(spec.x), y_(spec.y), left_(left), top_(top), width_(width), height_(height) {
  sx_ = width_ / (x_.max - x_.min);
  sy_ = height_ / (y_.max - y_.min);
  if (spec.equal_aspect) {
    const double s = std::min(sx_, sy_);
    const double cx = 0.5 * (x_.min + x_.max), cy = 0.5 * (y_.min + y_.max);
    x_ = {cx - 0.5 * width_ / s, cx + 0.5 * width_ / s};
    y_ = {cy - 0.5 * height_ / s, cy + 0.5 * height_ / s};
    sx_ = sy_ = s;
  }
  cairo_t* cr = canvas_.cr();
  const Rgb ink{0.15, 0.15, 0.15};
  const auto xticks = niceTicks(x_.min, x_.max, std::max(3, static_cast<int>(width_ / 90)));
  const auto yticks = niceTicks(y_.min, y_.max, std::max(3, static_cast<int>(height_ / 70)));
  cairo_set_line_width(cr, 1.0);
  if (spec.grid) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    for (double t : xticks) {
      const double px = std::round(toPixel(t, 0).x()) + 0.5;
      cairo_move_to(cr, px, top_), cairo_line_to(cr, px, top_ + height_);
    }
    for (double t : yticks) {
      const double py = std::round(toPixel(0, t).y()) + 0.5;
      cairo_move_to(cr, left_, py), cairo_line_to(cr, left_ + width_, py);
    }
    cairo_stroke(cr);
  }
  setColour(cr, ink);
  cairo_rectangle(cr, std::round(left_) + 0.5, std::round(top_) + 0.5, std::round(width_),
                  std::round(height_));
  cairo_stroke(cr);
  const double step_x = xticks.size() > 1 ? xticks[1] - xticks[0] : 1.0;
  const double step_y = yticks.size() > 1 ? yticks[1] - yticks[0] : 1.0;
  for (double t : xticks) {
    const double px = std::round(toPixel(t, 0).x()) + 0.5;
    cairo_move_to(cr, px, top_ + height_), cairo_line_to(cr, px, top_ + height_ + 5);
    cairo_stroke(cr);
    drawText(cr, tickLabel(t, step_x), px, top_ + height_ + 8, 12, 0.5, 0.0);
  }
  for (double t : yticks) {
    const double py = std::round(toPixel(0, t).y()) + 0.5;
    cairo_move_to(cr, left_ - 5, py), cairo_line_to(cr, left_, py);
    cairo_stroke(cr);
    drawText(cr, tickLabel(t, step_y), left_ - 8, py, 12, 1.0, 0.5);
  }
  drawText(cr, spec.x_label, left_ + 0.5 * width_, top_ + height_ + 28, 14, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, left_ - 58, top_ + 0.5 * height_);
  cairo_rotate(cr, -M_PI / 2);
  drawText(cr, spec.y_label, 0, 0, 14, 0.5, 0.5);
  cairo_restore(cr);
  if (!spec.title.empty()) drawText(cr, spec.title, left_ + 0.5 * width_, top_ - 12, 16, 0.5, 1.0, true);
}

Eigen::Vector2d Axes::toPixel(double x, double y) const {
  return {left_ + (x - x_.min) * sx_, top_ + height_ - (y - y_.min) * sy_};
}

void Axes::clip() const {
  cairo_t* cr = canvas_.cr();
  cairo_save(cr);
  cairo_rectangle(cr, left_, top_, width_, height_);
  cairo_clip(cr);
}

void Axes::unclip() const {
  cairo_restore(canvas_.cr());
}

// ---- plots ---------------------------------------------------------------------------------------
std::string renderPlot(const PlotSpec& spec, ImageFormat format) {
  std::vector<double> xs, ys;
  for (const auto& s : spec.series)
    for (const auto& p : s.points) xs.push_back(p.x()), ys.push_back(p.y());
  if (xs.empty()) throw core::InputError("", "plot", "no data points to plot");
  AxesSpec axes_spec;
  axes_spec.title = spec.title;
  axes_spec.x_label = spec.x_label;
  axes_spec.y_label = spec.y_label;
  axes_spec.x = spec.x_range ? *spec.x_range : extent(xs, 0.03);
  axes_spec.y = spec.y_range ? *spec.y_range : extent(ys, 0.08);
  axes_spec.equal_aspect = spec.equal_aspect;

  Canvas canvas(spec.width, spec.height, format);
  cairo_t* cr = canvas.cr();
  const double left = 80, top = spec.title.empty() ? 20 : 44, right = 24, bottom = 62;
  Axes axes(canvas, axes_spec, left, top, spec.width - left - right, spec.height - top - bottom);

  axes.clip();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    const Rgb colour = s.colour ? *s.colour : paletteColour(i);
    setColour(cr, colour);
    cairo_set_line_width(cr, s.line_width);
    const double dash[] = {8.0, 5.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    bool pen_down = false;
    for (const auto& p : s.points) {
      if (!p.allFinite()) {
        pen_down = false;  // a gap in the series
        continue;
      }
      const Eigen::Vector2d q = axes.toPixel(p);
      if (pen_down)
        cairo_line_to(cr, q.x(), q.y());
      else
        cairo_move_to(cr, q.x(), q.y());
      pen_down = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (s.markers)
      for (const auto& p : s.points) {
        if (!p.allFinite()) continue;
        const Eigen::Vector2d q = axes.toPixel(p);
        cairo_arc(cr, q.x(), q.y(), s.line_width + 1.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
  }
  cairo_set_line_width(cr, 1.0);
  for (std::size_t i = 0; i < spec.x_marks.size(); ++i) {
    const auto& m = spec.x_marks[i];
    const double x = std::round(axes.toPixel(m.x, 0).x()) + 0.5;
    const double dash[] = {4.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_move_to(cr, x, axes.top()), cairo_line_to(cr, x, axes.top() + axes.boxHeight());
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_save(cr);
    cairo_translate(cr, x + 3, axes.top() + 6);
    cairo_rotate(cr, M_PI / 2);
    drawText(cr, m.label, 0, 0, 10, 0.0, 1.0);
    cairo_restore(cr);
  }
  axes.unclip();

  // Legend in the upper right corner of the box.
  std::vector<std::size_t> entries;
  for (std::size_t i = 0; i < spec.series.size(); ++i)
    if (!spec.series[i].label.empty()) entries.push_back(i);
  if (!entries.empty()) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 12);
    double widest = 0;
    for (std::size_t i : entries) {
      cairo_text_extents_t te;
      cairo_text_extents(cr, spec.series[i].label.c_str(), &te);
      widest = std::max(widest, te.x_advance);
    }
    const double row = 18, w = widest + 52, h = row * entries.size() + 10;
    const double x0 = axes.left() + axes.boxWidth() - w - 10, y0 = axes.top() + 10;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const auto& s = spec.series[entries[k]];
      const double y = y0 + 5 + row * (k + 0.5);
      setColour(cr, s.colour ? *s.colour : paletteColour(entries[k]));
      cairo_set_line_width(cr, s.line_width);
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
      cairo_move_to(cr, x0 + 8, y), cairo_line_to(cr, x0 + 38, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      drawText(cr, s.label, x0 + 44, y, 12, 0.0, 0.5);
    }
  }
  return canvas.finish();
}

PlotSpec recordingPlot(const world::Recording& r, const std::vector<std::string>& series) {
  const auto fail = [](const std::string& entry, const std::string& reason) -> void {
    throw core::InputError("", "--series", "\"" + entry + "\": " + reason, core::ExitCode::Usage);
  };
  if (series.empty()) fail("", "give at least one series");
  if (r.frames.empty()) throw core::InputError("", "frames", "the recording has no frames to plot");
  PlotSpec plot;
  std::string kind;  // "path:PLANE", "position" or "angle"
  for (const auto& entry : series) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t colon; (colon = entry.find(':', start)) != std::string::npos; start = colon + 1)
      parts.push_back(entry.substr(start, colon - start));
    parts.push_back(entry.substr(start));
    if (parts.size() != 3) fail(entry, "expected three parts separated by ':' (e.g. marker:com:yz)");
    Series line;
    std::string this_kind;
    if (parts[0] == "angle") {
      const int a = r.findBody(parts[1]), b = r.findBody(parts[2]);
      if (a < 0) fail(entry, "no body named " + parts[1]);
      if (b < 0) fail(entry, "no body named " + parts[2]);
      this_kind = "angle";
      line.label = "angle " + parts[1] + " / " + parts[2];
      for (const auto& f : r.frames)
        line.points.push_back({f.time, f.bodies[a].orientation.angularDistance(f.bodies[b].orientation)});
    } else if (parts[0] == "marker" || parts[0] == "body") {
      const bool marker = parts[0] == "marker";
      const int index = marker ? r.findMarker(parts[1]) : r.findBody(parts[1]);
      if (index < 0) fail(entry, std::string("no ") + (marker ? "marker" : "body") + " named " + parts[1]);
      const auto at = [&](const world::RecordingFrame& f) -> Eigen::Vector3d {
        return marker ? f.markers[index] : f.bodies[index].position;
      };
      const std::string& what = parts[2];
      const auto axis = [&](char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; };
      if (what.size() == 2 && axis(what[0]) >= 0 && axis(what[1]) >= 0 && what[0] != what[1]) {
        this_kind = "path:" + what;
        line.label = parts[1];
        for (const auto& f : r.frames) line.points.push_back({at(f)[axis(what[0])], at(f)[axis(what[1])]});
        plot.x_label = std::string(1, what[0]) + " [m]";
        plot.y_label = std::string(1, what[1]) + " [m]";
        plot.equal_aspect = true;
      } else if (what.size() == 1 && axis(what[0]) >= 0) {
        this_kind = "position";
        line.label = parts[1] + " " + what;
        for (const auto& f : r.frames) line.points.push_back({f.time, at(f)[axis(what[0])]});
      } else {
        fail(entry, "the last part must be x, y, z or a plane xy, xz, yz");
      }
    } else {
      fail(entry, "must start with marker, body or angle");
    }
    if (!kind.empty() && kind != this_kind)
      fail(entry, "cannot share a plot with the series before it (" + kind + " vs " + this_kind + ")");
    kind = this_kind;
    plot.series.push_back(line);
  }
  if (kind == "position" || kind == "angle") {
    for (const auto& e : r.events)
      if (e.kind != world::EventKind::ModeChange) plot.x_marks.push_back({e.time, e.text});
    plot.x_label = "time [s]";
    plot.y_label = kind == "angle" ? "angle [rad]" : "position [m]";
  }
  plot.title = r.robot_name + " in " + r.world_name +
               (kind.rfind("path:", 0) == 0 ? ": path in the " + kind.substr(5) + " plane" : "");
  return plot;
}

void writePlot(const PlotSpec& spec, const std::string& path) {
  const ImageFormat format = imageFormatFor(path);
  std::string bytes;
  try {
    bytes = renderPlot(spec, format);
  } catch (const core::InputError& e) {
    throw core::InputError(path, e.field(), e.reason(), e.code());
  }
  core::writeOutputFile(path, bytes);
}

}  // namespace mloco::apps
