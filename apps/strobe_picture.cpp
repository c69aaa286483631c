#include "apps/strobe_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/errors.hpp"
#include "core/output_file.hpp"

namespace mloco::apps {
namespace {

using world::Recording;

constexpr double kLeft = 80, kTop = 50, kRight = 30, kTimeBar = 190;

// Along the view direction x, the front view shows only world features that come this close to the
// robot at one of the drawn instants [m] (see kFrontBand in strobe_picture.hpp).
constexpr double kFrontBand = kStrobeFrontBand;

// A union of closed intervals of x; empty = no limit (the side view draws everything).
class DepthBand {
 public:
  static DepthBand all() { return DepthBand(); }
  void add(double lo, double hi) { intervals_.push_back({lo, hi}); }
  bool limited() const { return !intervals_.empty(); }
  bool overlaps(double lo, double hi) const {
    if (!limited()) return true;
    for (const auto& i : intervals_)
      if (hi >= i.first && lo <= i.second) return true;
    return false;
  }
  bool contains(double x) const { return overlaps(x, x); }
  template <typename Points>
  bool overlapsPoints(const Points& points) const {
    if (points.empty()) return false;
    double lo = points[0].x(), hi = points[0].x();
    for (const auto& p : points) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
    return overlaps(lo, hi);
  }

 private:
  std::vector<std::pair<double, double>> intervals_;
};

// Orthographic projection of a view: picture coordinates (u right, v up) and depth (larger = farther).
struct Projection {
  StrobeView view;
  Eigen::Vector2d uv(const Eigen::Vector3d& p) const {
    return view == StrobeView::Side ? Eigen::Vector2d(p.x(), p.z()) : Eigen::Vector2d(p.y(), p.z());
  }
  double depth(const Eigen::Vector3d& p) const { return view == StrobeView::Side ? p.y() : -p.x(); }
};

// Points on the surface whose projections' convex hull is the shape's silhouette.
std::vector<Eigen::Vector3d> silhouettePoints(world::RecordedShape::Kind kind, const Eigen::Vector3d& size,
                                              const Eigen::Isometry3d& X_WS) {
  std::vector<Eigen::Vector3d> points;
  if (kind == world::RecordedShape::Kind::Box) {
    for (int i = 0; i < 8; ++i)
      points.push_back(X_WS * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * size.x(),
                                              (i & 2 ? 0.5 : -0.5) * size.y(),
                                              (i & 4 ? 0.5 : -0.5) * size.z()));
  } else if (kind == world::RecordedShape::Kind::Cylinder) {
    const int n = 24;
    for (int end = -1; end <= 1; end += 2)
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        points.push_back(
            X_WS * Eigen::Vector3d(size.x() * std::cos(a), size.x() * std::sin(a), 0.5 * end * size.y()));
      }
  }
  return points;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

Eigen::Isometry3d isometry(const world::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(pose.position);
  X.rotate(pose.orientation);
  return X;
}

// The picture's data box: the robot over the whole episode, nearby branches and the ground.
Eigen::Isometry3d boxPose(const world::RecordedBox& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(b.center);
  X.rotate(Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()));
  X.rotate(Eigen::AngleAxisd(b.pitch, Eigen::Vector3d::UnitY()));
  return X;
}

// How far shapes stick out of their body origins [m].
double shapeReach(const Recording& r) {
  double reach = 0.05;
  for (const auto& b : r.bodies)
    for (const auto& s : b.shapes) reach = std::max(reach, s.X_BS.position.norm() + 0.5 * s.size.norm());
  return reach;
}

// The front view's band: per drawn instant, the robot's x extent (body origins +- the shapes' reach)
// widened by kFrontBand on both sides.
DepthBand frontBand(const Recording& r, const std::vector<std::size_t>& shown) {
  DepthBand band;
  const double reach = shapeReach(r);
  for (std::size_t i : shown) {
    const auto& bodies = r.frames[i].bodies;
    if (bodies.empty()) continue;
    double lo = bodies[0].position.x(), hi = lo;
    for (const auto& p : bodies) lo = std::min(lo, p.position.x()), hi = std::max(hi, p.position.x());
    band.add(lo - reach - kFrontBand, hi + reach + kFrontBand);
  }
  return band;
}

std::vector<Eigen::Vector3d> branchPoints(const world::RecordedBranch& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(b.center);
  X.rotate(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b.direction));
  return silhouettePoints(world::RecordedShape::Kind::Cylinder, {b.radius, b.length, 0}, X);
}

std::vector<Eigen::Vector3d> boxPoints(const world::RecordedBox& b) {
  return silhouettePoints(world::RecordedShape::Kind::Box, b.size, boxPose(b));
}

struct Layout {
  Projection projection;
  DepthBand band;
  AxesSpec axes;
  double left = kLeft, top = kTop, width = 0, height = 0;

  // A ramp within 1 m of the robot's extent is shown whole (its slab's top corners), so that a walk
  // on it shows where it starts and ends.
  void includeRamp(const world::RecordedBox& b, const Range& u0, std::vector<double>& us,
                   std::vector<double>& vs) const {
    const Eigen::Isometry3d X = boxPose(b);
    std::vector<Eigen::Vector2d> top;
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        top.push_back(projection.uv(X * Eigen::Vector3d(sx * b.size.x(), sy * b.size.y(), 0.5 * b.size.z())));
    double lo = top[0].x(), hi = top[0].x();
    for (const auto& q : top) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
    if (hi < u0.min - 1.0 || lo > u0.max + 1.0) return;
    for (const auto& q : top) us.push_back(q.x()), vs.push_back(q.y());
  }

  Layout(const Recording& r, const StrobeOptions& o)
      : projection{o.view},
        band(o.view == StrobeView::Front ? frontBand(r, strobeFrames(r, o.instants)) : DepthBand::all()) {
    width = o.width - kLeft - kRight;
    height = o.height - kTop - kTimeBar;
    std::vector<double> us, vs;
    const double reach = shapeReach(r);
    for (const auto& f : r.frames) {
      for (const auto& p : f.bodies) {
        const Eigen::Vector2d q = projection.uv(p.position);
        us.push_back(q.x() - reach), us.push_back(q.x() + reach);
        vs.push_back(q.y() - reach), vs.push_back(q.y() + reach);
      }
    }
    const Range u0 = extent(us, 0.0), v0 = extent(vs, 0.0);
    for (const auto& b : r.scene.branches) {
      if (!band.overlapsPoints(branchPoints(b))) continue;
      const Eigen::Vector2d q = projection.uv(b.center);
      if (q.x() > u0.min - 1.0 && q.x() < u0.max + 1.0 && q.y() > v0.min - 1.0 && q.y() < v0.max + 1.0)
        us.push_back(q.x()), vs.push_back(q.y() + 3 * b.radius);
    }
    for (const auto& b : r.scene.boxes)
      if (b.kind == world::RecordedBox::Kind::Ramp && band.overlapsPoints(boxPoints(b)))
        includeRamp(b, u0, us, vs);
    if (r.scene.ground_enabled) vs.push_back(r.scene.ground_height - 0.15);
    axes.x = extent(us, 0.08);
    axes.y = extent(vs, 0.06);
    axes.equal_aspect = true;
    axes.x_label = o.view == StrobeView::Side ? "x [m]" : "y [m]";
    axes.y_label = "z [m]";
  }
};

Rgb mix(const Rgb& a, const Rgb& b, double s) {
  return {a.r + (b.r - a.r) * s, a.g + (b.g - a.g) * s, a.b + (b.b - a.b) * s};
}

std::string formatTime(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", t);
  return buffer;
}

void fillPolygon(cairo_t* cr, const Axes& axes, const std::vector<Eigen::Vector2d>& uv, const Rgb& fill,
                 double alpha, const Rgb& line, double line_width) {
  if (uv.empty()) return;
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const Eigen::Vector2d q = axes.toPixel(uv[i]);
    if (i == 0)
      cairo_move_to(cr, q.x(), q.y());
    else
      cairo_line_to(cr, q.x(), q.y());
  }
  cairo_close_path(cr);
  setColour(cr, fill, alpha);
  cairo_fill_preserve(cr);
  setColour(cr, line);
  cairo_set_line_width(cr, line_width);
  cairo_stroke(cr);
}

// A box's silhouette. A ramp's slab reaches below the ground, so it is drawn above the ground only.
void drawBox(cairo_t* cr, const Axes& axes, const world::RecordedScene& s, const Projection& proj,
             const world::RecordedBox& b) {
  std::vector<Eigen::Vector2d> uv;
  for (const auto& p : boxPoints(b)) uv.push_back(proj.uv(p));
  const bool wall = b.kind == world::RecordedBox::Kind::Wall;
  const bool ramp = b.kind == world::RecordedBox::Kind::Ramp;
  const Rgb fill = wall ? Rgb{0.62, 0.62, 0.66} : ramp ? Rgb{0.70, 0.62, 0.46} : Rgb{0.78, 0.72, 0.60};
  cairo_save(cr);
  if (ramp && s.ground_enabled) {
    const double ground_y = axes.toPixel(0.0, s.ground_height).y();
    cairo_rectangle(cr, -1e4, -1e4, 2e4, ground_y + 1e4);
    cairo_clip(cr);
  }
  fillPolygon(cr, axes, convexHull(uv), fill, 1.0, {0.3, 0.3, 0.3}, 1.0);
  cairo_restore(cr);
}

// The highest heightfield sample across the view direction at each position along the picture, of
// the samples within the band; empty when none is.
std::vector<Eigen::Vector2d> heightfieldProfile(const world::RecordedHeightfield& h, const Projection& proj,
                                                const DepthBand& band) {
  const bool along_x = proj.view == StrobeView::Side;
  const int n = along_x ? h.nx : h.ny, m = along_x ? h.ny : h.nx;
  std::vector<Eigen::Vector2d> outline;
  for (int i = 0; i < n; ++i) {
    double top = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < m; ++j) {
      const double x = h.origin.x() + (along_x ? i : j) * h.cell;
      if (!band.contains(x)) continue;
      top = std::max(top, double(along_x ? h.heights[j * h.nx + i] : h.heights[i * h.nx + j]));
    }
    if (!std::isfinite(top)) continue;
    const double u = (along_x ? h.origin.x() : h.origin.y()) + i * h.cell;
    outline.push_back({u, top});
  }
  return outline;
}

void drawScene(cairo_t* cr, const Axes& axes, const Recording& r, const Projection& proj,
               const DepthBand& band) {
  const auto& s = r.scene;
  const Rgb soil{0.87, 0.80, 0.66}, soil_line{0.45, 0.35, 0.2};
  const double bottom = axes.y().min - 1.0;
  if (s.ground_enabled) {
    const double g = s.ground_height;
    fillPolygon(cr, axes,
                {{axes.x().min - 1, g},
                 {axes.x().max + 1, g},
                 {axes.x().max + 1, bottom},
                 {axes.x().min - 1, bottom}},
                soil, 1.0, soil_line, 0.0);
    for (const auto& w : s.water) {
      if (!band.overlaps(w.area.min.x(), w.area.max.x())) continue;
      const double lo = proj.view == StrobeView::Side ? w.area.min.x() : w.area.min.y();
      const double hi = proj.view == StrobeView::Side ? w.area.max.x() : w.area.max.y();
      const bool water = w.kind == world::WaterSpec::Kind::Water;
      fillPolygon(cr, axes, {{lo, g}, {hi, g}, {hi, g - w.depth}, {lo, g - w.depth}}, {1, 1, 1}, 1.0,
                  {1, 1, 1}, 0.0);
      if (water)
        fillPolygon(cr, axes, {{lo, g - 0.03}, {hi, g - 0.03}, {hi, g - w.depth}, {lo, g - w.depth}},
                    {0.55, 0.75, 0.95}, 1.0, {0.25, 0.45, 0.75}, 1.0);
      cairo_set_source_rgb(cr, 0.25, 0.35, 0.6);
      drawText(cr, w.name + (water ? " (water)" : " (gap)"), axes.toPixel(0.5 * (lo + hi), g).x(),
               axes.toPixel(0, g - 0.06).y(), 11, 0.5, 0.0);
    }
    const Eigen::Vector2d a = axes.toPixel(axes.x().min - 1, g), b = axes.toPixel(axes.x().max + 1, g);
    setColour(cr, soil_line);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, a.x(), a.y()), cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }
  for (const auto& h : s.heightfields) {
    std::vector<Eigen::Vector2d> outline = heightfieldProfile(h, proj, band);
    if (outline.empty()) continue;
    const double base = s.ground_height;
    outline.push_back({outline.back().x(), base});
    outline.push_back({outline.front().x(), base});
    fillPolygon(cr, axes, outline, {0.72, 0.64, 0.50}, 1.0, soil_line, 1.0);
  }
  for (const auto& b : s.boxes)
    if (band.overlapsPoints(boxPoints(b))) drawBox(cr, axes, s, proj, b);
  std::vector<std::pair<Eigen::Vector2d, std::string>> labels;
  for (const auto& b : s.branches) {
    const auto points = branchPoints(b);
    if (!band.overlapsPoints(points)) continue;
    std::vector<Eigen::Vector2d> uv;
    for (const auto& p : points) uv.push_back(proj.uv(p));
    const auto hull = convexHull(uv);
    // Branches seen end-on are tiny: give them at least a readable size.
    const Eigen::Vector2d c = axes.toPixel(proj.uv(b.center));
    const double min_radius = 5.0;
    if (b.radius * axes.pixelsPerUnitX() < min_radius && std::abs(proj.uv(b.direction).norm()) < 0.2) {
      cairo_arc(cr, c.x(), c.y(), min_radius, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 0.42, 0.27, 0.12);
      cairo_fill(cr);
    } else {
      fillPolygon(cr, axes, hull, {0.48, 0.31, 0.15}, 1.0, {0.3, 0.18, 0.08}, 1.0);
    }
    // Branches that project onto one spot share one label.
    bool merged = false;
    for (auto& l : labels)
      if ((l.first - c).norm() < 15.0) {
        l.second += ", " + b.name;
        merged = true;
        break;
      }
    if (!merged) labels.push_back({c, b.name});
  }
  cairo_set_source_rgb(cr, 0.3, 0.18, 0.08);
  for (const auto& l : labels) drawText(cr, l.second, l.first.x() + 9, l.first.y() - 9, 12, 0.0, 1.0, true);
}

void drawRobot(cairo_t* cr, const Axes& axes, const Recording& r, const Projection& proj,
               const world::RecordingFrame& f, double shade) {
  struct Item {
    double depth;
    std::vector<Eigen::Vector2d> hull;
    Eigen::Vector2d centre;
    double radius;  // > 0 for spheres
    Rgb colour;
  };
  std::vector<Item> items;
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    const Eigen::Isometry3d X_WB = isometry(f.bodies[b]);
    for (const auto& s : r.bodies[b].shapes) {
      const Eigen::Isometry3d X_WS = X_WB * isometry(s.X_BS);
      Item item{proj.depth(X_WS.translation()),
                {},
                proj.uv(X_WS.translation()),
                0.0,
                {s.colour.r, s.colour.g, s.colour.b}};
      if (s.kind == world::RecordedShape::Kind::Sphere) {
        item.radius = s.size.x();
      } else {
        std::vector<Eigen::Vector2d> uv;
        for (const auto& p : silhouettePoints(s.kind, s.size, X_WS)) uv.push_back(proj.uv(p));
        item.hull = convexHull(uv);
      }
      items.push_back(item);
    }
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });
  // Early instants pale, late ones in the link colours darkened: like a long-exposure photograph.
  for (const auto& item : items) {
    const Rgb full = mix(item.colour, {0, 0, 0}, 0.25 * shade);
    const Rgb fill = mix({0.93, 0.93, 0.93}, full, 0.25 + 0.75 * shade);
    const Rgb line = mix(fill, {0, 0, 0}, 0.45);
    if (item.radius > 0) {
      const Eigen::Vector2d c = axes.toPixel(item.centre);
      cairo_arc(cr, c.x(), c.y(), item.radius * axes.pixelsPerUnitX(), 0, 2 * M_PI);
      setColour(cr, fill, 0.92);
      cairo_fill_preserve(cr);
      setColour(cr, line);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    } else {
      fillPolygon(cr, axes, item.hull, fill, 0.92, line, 1.0);
    }
  }
}

void drawMarkerPaths(cairo_t* cr, const Axes& axes, const Recording& r, const Projection& proj) {
  for (std::size_t m = 0; m < r.marker_names.size(); ++m) {
    setColour(cr, paletteColour(m), 0.8);
    cairo_set_line_width(cr, 1.5);
    const double dash[] = {5.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      const Eigen::Vector2d q = axes.toPixel(proj.uv(r.frames[i].markers[m]));
      if (i == 0)
        cairo_move_to(cr, q.x(), q.y());
      else
        cairo_line_to(cr, q.x(), q.y());
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

// Legend of the marker paths, top left inside the box.
void drawMarkerLegend(cairo_t* cr, const Axes& axes, const Recording& r) {
  if (r.marker_names.empty()) return;
  const double x0 = axes.left() + 10, y0 = axes.top() + 10, row = 17;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x0, y0, 150, row * r.marker_names.size() + 24);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  drawText(cr, "marker paths", x0 + 6, y0 + 5, 11, 0.0, 0.0, true);
  for (std::size_t m = 0; m < r.marker_names.size(); ++m) {
    const double y = y0 + 26 + row * m;
    setColour(cr, paletteColour(m));
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, x0 + 6, y), cairo_line_to(cr, x0 + 30, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    drawText(cr, r.marker_names[m], x0 + 36, y, 11, 0.0, 0.5);
  }
}

// The strip below the picture: modes, strobe instants (shaded like the robot) and events over time.
void drawTimeBar(cairo_t* cr, const Recording& r, const std::vector<std::size_t>& shown, double left,
                 double top, double width) {
  const double t0 = r.startTime(), t1 = std::max(r.endTime(), t0 + 1e-6);
  const auto px = [&](double t) { return left + (t - t0) / (t1 - t0) * width; };
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  drawText(cr, "modes", left - 8, top + 9, 11, 1.0, 0.5);
  drawText(cr, "instants", left - 8, top + 33, 11, 1.0, 0.5);
  drawText(cr, "events", left - 8, top + 60, 11, 1.0, 0.5);
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const double a = px(std::max(r.modes[i].time, t0));
    const double b = i + 1 < r.modes.size() ? px(std::min(r.modes[i + 1].time, t1)) : px(t1);
    if (b <= a) continue;
    setColour(cr, mix(paletteColour(i), {1, 1, 1}, 0.45));
    cairo_rectangle(cr, a, top, b - a, 18);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_save(cr);
    cairo_rectangle(cr, a, top, b - a, 18);
    cairo_clip(cr);
    drawText(cr, r.modes[i].mode, a + 4, top + 9, 11, 0.0, 0.5);
    cairo_restore(cr);
  }
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left + 0.5, top + 0.5, width, 18);
  cairo_stroke(cr);
  // Instants: ticks in the shade the robot has at that instant.
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double shade = shown.size() > 1 ? double(k) / double(shown.size() - 1) : 1.0;
    const double t = r.frames[shown[k]].time;
    setColour(cr, mix({0.8, 0.8, 0.8}, {0.1, 0.1, 0.1}, shade));
    cairo_rectangle(cr, px(t) - 4, top + 24, 8, 16);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  drawText(cr, formatTime(t0), left, top + 43, 10, 0.0, 0.0);
  drawText(cr, formatTime(r.endTime()), left + width, top + 43, 10, 1.0, 0.0);
  // Events: a triangle and its text, each text in the first row where it does not overlap another;
  // a text with no row free is left out (the triangle stays; the replay page lists every event).
  // Falls and divergence take their rows first. Mode changes are left out: the modes row shows them.
  std::vector<std::vector<std::pair<double, double>>> rows(4);
  int hidden = 0;
  const auto bad = [](const world::EventKind k) {
    return k == world::EventKind::Fall || k == world::EventKind::Diverged;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& e : r.events) {
      if (e.kind == world::EventKind::ModeChange || bad(e.kind) != (pass == 0)) continue;
      const double x = px(e.time), y = top + 58;
      if (bad(e.kind))
        cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
      else
        cairo_set_source_rgb(cr, 0.1, 0.3, 0.7);
      cairo_move_to(cr, x, y - 6), cairo_line_to(cr, x + 6, y + 5), cairo_line_to(cr, x - 6, y + 5);
      cairo_close_path(cr);
      cairo_fill(cr);
      const std::string label =
          std::string(world::eventKindName(e.kind)) + ": " + e.text + " (" + formatTime(e.time) + ")";
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, 11);
      cairo_text_extents_t te;
      cairo_text_extents(cr, label.c_str(), &te);
      // Right-align texts that would run past the bar's end.
      const double x0 = x + 8 + te.x_advance > left + width ? x - 8 - te.x_advance : x - 4;
      const double x1 = x0 + te.x_advance;
      std::size_t row = 0;
      const auto overlaps = [&](const std::pair<double, double>& span) {
        return x0 < span.second + 10 && span.first < x1 + 10;
      };
      while (row < rows.size() && std::any_of(rows[row].begin(), rows[row].end(), overlaps)) ++row;
      if (row == rows.size()) {
        ++hidden;
        continue;
      }
      rows[row].push_back({x0, x1});
      drawText(cr, label, x0, y + 10 + 15 * row, 11, 0.0, 0.0);
    }
  if (hidden > 0) {
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    drawText(cr, "+" + std::to_string(hidden) + " more", left - 8, top + 76, 10, 1.0, 0.5);
    drawText(cr, "(replay page)", left - 8, top + 90, 9, 1.0, 0.5);
  }
}

}  // namespace

StrobeView parseStrobeView(const std::string& name) {
  if (name == "side") return StrobeView::Side;
  if (name == "front") return StrobeView::Front;
  throw core::InputError("", "--view", "must be side or front, not \"" + name + "\"", core::ExitCode::Usage);
}

std::vector<std::size_t> strobeFrames(const Recording& r, int instants) {
  if (r.frames.empty()) throw core::InputError("", "frames", "the recording has no frames to draw");
  if (instants < 1) throw core::InputError("", "--frames", "must be at least 1", core::ExitCode::Usage);
  std::vector<std::size_t> shown;
  const double t0 = r.startTime(), t1 = r.endTime();
  for (int k = 0; k < instants; ++k) {
    const double t = instants == 1 ? t1 : t0 + (t1 - t0) * k / (instants - 1);
    // The frame nearest to t.
    const auto it =
        std::lower_bound(r.frames.begin(), r.frames.end(), t,
                         [](const world::RecordingFrame& f, double time) { return f.time < time; });
    std::size_t i = static_cast<std::size_t>(it - r.frames.begin());
    if (i == r.frames.size() || (i > 0 && t - r.frames[i - 1].time < r.frames[i].time - t)) --i;
    if (shown.empty() || shown.back() != i) shown.push_back(i);
  }
  return shown;
}

Eigen::Vector2d strobePixel(const Recording& r, const StrobeOptions& o, const Eigen::Vector3d& p_W) {
  const Layout layout(r, o);
  Canvas scratch(1, 1, ImageFormat::Png);
  const Axes axes(scratch, layout.axes, layout.left, layout.top, layout.width, layout.height);
  return axes.toPixel(layout.projection.uv(p_W));
}

std::string renderStrobe(const Recording& r, const StrobeOptions& o, ImageFormat format) {
  const auto shown = strobeFrames(r, o.instants);
  Layout layout(r, o);
  const double period = shown.size() > 1 ? r.frames[shown[1]].time - r.frames[shown[0]].time : 0.0;
  char title[256];
  std::snprintf(title, sizeof title,
                "%s in %s: %s view, %zu instants every %.2f s (%.2f-%.2f s), later = darker",
                r.robot_name.c_str(), r.world_name.c_str(),
                o.view == StrobeView::Side ? "side (x-z)" : "front (y-z, scene near the robot in x)",
                shown.size(), period, r.startTime(), r.endTime());
  layout.axes.title = title;
  Canvas canvas(o.width, o.height, format);
  cairo_t* cr = canvas.cr();
  Axes axes(canvas, layout.axes, layout.left, layout.top, layout.width, layout.height);
  axes.clip();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  drawScene(cr, axes, r, layout.projection, layout.band);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double shade = shown.size() > 1 ? double(k) / double(shown.size() - 1) : 1.0;
    drawRobot(cr, axes, r, layout.projection, r.frames[shown[k]], shade);
  }
  drawMarkerPaths(cr, axes, r, layout.projection);
  axes.unclip();
  drawMarkerLegend(cr, axes, r);
  drawTimeBar(cr, r, shown, layout.left, o.height - kTimeBar + 58, layout.width);
  return canvas.finish();
}

void writeStrobe(const Recording& r, const StrobeOptions& o, const std::string& path) {
  const ImageFormat format = imageFormatFor(path);
  core::writeOutputFile(path, renderStrobe(r, o, format));
}

}  // namespace mloco::apps
