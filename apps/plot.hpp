#pragma once
// Small cairo plotting: line series on axes with 1-2-5 ticks, labels with units, a title and a legend,
// written as PNG or SVG (by the output's extension). Canvas and Axes are the building blocks, also
// used by the stroboscopic picture; writePlot is the one-call API for time series and trajectories.
#include <cairo.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "world/recording.hpp"

namespace mloco::apps {

enum class ImageFormat { Png, Svg };

/// Png for "*.png", Svg for "*.svg" (any case); throws core::InputError(path, "", reason) otherwise.
ImageFormat imageFormatFor(const std::string& path);

struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

/// The i-th colour of a palette that stays distinguishable in print.
Rgb paletteColour(std::size_t i);

/// A cairo surface of width x height [px] that renders to PNG or SVG bytes.
class Canvas {
 public:
  Canvas(int width, int height, ImageFormat format);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// Finishes drawing and returns the encoded image. Call once.
  std::string finish();
  /// finish() and write the bytes to `path` atomically (no half-written file on failure).
  void save(const std::string& path);

 private:
  int width_;
  int height_;
  ImageFormat format_;
  std::string svg_bytes_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Data range of one axis.
struct Range {
  double min = 0.0;
  double max = 1.0;
};

/// What an axes box shows: ranges, labels with units ("time [s]"), title.
struct AxesSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  Range x;
  Range y;
  /// One data unit is as long on x as on y (pictures of space); ranges grow to fill the box.
  bool equal_aspect = false;
  bool grid = true;
};

/// A placed axes box: maps data coordinates to canvas pixels.
class Axes {
 public:
  /// Draws frame, grid, ticks, tick labels, axis labels and title inside the pixel box
  /// (left, top, width, height) and keeps the mapping; later drawing is clipped by clip().
  Axes(Canvas& canvas, const AxesSpec& spec, double left, double top, double width, double height);

  Eigen::Vector2d toPixel(double x, double y) const;
  Eigen::Vector2d toPixel(const Eigen::Vector2d& p) const { return toPixel(p.x(), p.y()); }
  double pixelsPerUnitX() const { return sx_; }
  double pixelsPerUnitY() const { return sy_; }
  const Range& x() const { return x_; }
  const Range& y() const { return y_; }
  /// Restricts drawing to the inside of the box (cairo_save; undo with unclip()).
  void clip() const;
  void unclip() const;
  /// The box in pixels.
  double left() const { return left_; }
  double top() const { return top_; }
  double boxWidth() const { return width_; }
  double boxHeight() const { return height_; }

 private:
  Canvas& canvas_;
  Range x_;
  Range y_;
  double left_, top_, width_, height_;
  double sx_ = 1.0;
  double sy_ = 1.0;
};

/// Tick positions for [min, max]: multiples of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> niceTicks(double min, double max, int target = 6);

/// One line of a plot.
struct Series {
  std::string label;  ///< legend entry; "" keeps the series out of the legend
  std::vector<Eigen::Vector2d> points;
  std::optional<Rgb> colour;  ///< default: paletteColour(index)
  bool dashed = false;
  bool markers = false;     ///< a dot at every point
  double line_width = 2.0;  ///< [px]
};

/// A labelled vertical line, e.g. an event in a time series.
struct XMark {
  double x = 0.0;
  std::string label;
};

struct PlotSpec {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "y [m]"
  std::string y_label;
  std::vector<Series> series;
  std::vector<XMark> x_marks;    ///< dashed grey vertical lines with their labels
  std::optional<Range> x_range;  ///< default: the data's extent plus a margin
  std::optional<Range> y_range;
  bool equal_aspect = false;
  int width = 900;   ///< [px]
  int height = 600;  ///< [px]
};

/// Renders the plot as image bytes.
std::string renderPlot(const PlotSpec& spec, ImageFormat format);
/// Renders and writes the plot to `path` (PNG or SVG by extension). Throws core::InputError for an
/// unknown extension, a plot without any point, or a failed write.
void writePlot(const PlotSpec& spec, const std::string& path);

/// A plot of recorded quantities. Each entry of `series` is one of
///   marker:NAME:PLANE or body:NAME:PLANE  with PLANE xy, xz or yz: the path in that plane [m];
///   marker:NAME:AXIS  or body:NAME:AXIS   with AXIS x, y or z: that coordinate over time [m];
///   angle:BODY_A:BODY_B                    the rotation angle between two bodies over time [rad]
///                                          (a hinge's joint angle up to its zero).
/// Time series mark the recording's events (except mode changes) as vertical lines.
/// Paths and time series cannot share a plot, nor can paths in different planes. Throws core::InputError("",
/// "--series", reason) for a bad entry.
PlotSpec recordingPlot(const world::Recording& recording, const std::vector<std::string>& series);

/// Text helpers shared by the pictures: draws `text` with its reference point at (x, y) [px];
/// align_x / align_y in [0, 1] pick the anchor (0 = left/top, 0.5 = centre, 1 = right/bottom).
void drawText(cairo_t* cr, const std::string& text, double x, double y, double size, double align_x = 0.0,
              double align_y = 0.0, bool bold = false);
void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

/// The extent of a set of points with a relative margin; a degenerate extent is widened.
Range extent(const std::vector<double>& values, double margin = 0.05);

}  // namespace mloco::apps
