#include "world/rough_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mloco::world {
namespace {

/// splitmix64's finaliser: a well-mixed 64-bit value from any input, integer ops only (portable).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Value in [0, 1) attached to lattice point (i, j) of octave `octave`.
double latticeValue(std::uint32_t seed, int octave, long i, long j) {
  std::uint64_t h = mix(seed);
  h = mix(h ^ static_cast<std::uint64_t>(octave));
  h = mix(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)));
  h = mix(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(j)) << 32));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // 53 random bits
}

double smoothstep(double t) {
  return t * t * (3.0 - 2.0 * t);
}

/// Smoothly interpolated lattice noise in [0, 1) at (u, v) in lattice units.
double valueNoise(std::uint32_t seed, int octave, double u, double v) {
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const long i = static_cast<long>(fu);
  const long j = static_cast<long>(fv);
  const double su = smoothstep(u - fu);
  const double sv = smoothstep(v - fv);
  const double a = latticeValue(seed, octave, i, j);
  const double b = latticeValue(seed, octave, i + 1, j);
  const double c = latticeValue(seed, octave, i, j + 1);
  const double d = latticeValue(seed, octave, i + 1, j + 1);
  return (a + (b - a) * su) * (1.0 - sv) + (c + (d - c) * su) * sv;
}

}  // namespace

Eigen::Vector2d HeightGrid::extent() const {
  return {cell * std::max(nx - 1, 0), cell * std::max(ny - 1, 0)};
}

double HeightGrid::maxHeight() const {
  return heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end());
}

double HeightGrid::at(double x, double y) const {
  if (nx < 2 || ny < 2) return 0.0;
  const double u = (x - origin.x()) / cell;
  const double v = (y - origin.y()) / cell;
  if (!(u >= 0.0 && v >= 0.0 && u <= nx - 1 && v <= ny - 1)) return 0.0;
  // The last row/column belongs to the cell before it, so u == nx-1 interpolates exactly.
  const int ix = std::min(static_cast<int>(u), nx - 2);
  const int iy = std::min(static_cast<int>(v), ny - 2);
  const double fu = u - ix;
  const double fv = v - iy;
  const double h00 = sample(ix, iy), h10 = sample(ix + 1, iy);
  const double h01 = sample(ix, iy + 1), h11 = sample(ix + 1, iy + 1);
  return (h00 + (h10 - h00) * fu) * (1.0 - fv) + (h01 + (h11 - h01) * fu) * fv;
}

double HeightGrid::slopeAt(double x, double y) const {
  if (nx < 2 || ny < 2) return 0.0;
  const double u = (x - origin.x()) / cell;
  const double v = (y - origin.y()) / cell;
  if (!(u >= 0.0 && v >= 0.0 && u <= nx - 1 && v <= ny - 1)) return 0.0;
  const int ix = std::min(static_cast<int>(u), nx - 2);
  const int iy = std::min(static_cast<int>(v), ny - 2);
  const double fu = u - ix;
  const double fv = v - iy;
  const double h00 = sample(ix, iy), h10 = sample(ix + 1, iy);
  const double h01 = sample(ix, iy + 1), h11 = sample(ix + 1, iy + 1);
  // Partial derivatives of the bilinear patch, per metre.
  const double dx = ((h10 - h00) * (1.0 - fv) + (h11 - h01) * fv) / cell;
  const double dy = ((h01 - h00) * (1.0 - fu) + (h11 - h10) * fu) / cell;
  return std::hypot(dx, dy);
}

double HeightGrid::roughnessAt(double x, double y, double radius) const {
  if (!(radius > 0.0) || nx < 2 || ny < 2) return 0.0;
  const double step = std::min(cell, 0.5 * radius);
  const int n = static_cast<int>(std::floor(radius / step));
  double sum = 0.0, sum_sq = 0.0;
  int count = 0;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double ox = i * step, oy = j * step;
      if (ox * ox + oy * oy > radius * radius) continue;
      const double h = at(x + ox, y + oy);
      sum += h;
      sum_sq += h * h;
      ++count;
    }
  const double mean = sum / count;
  return std::sqrt(std::max(0.0, sum_sq / count - mean * mean));
}

HeightGrid makeRoughHeights(const RoughSpec& spec) {
  HeightGrid grid;
  grid.cell = spec.cell;
  grid.origin = spec.area.min;
  const Eigen::Vector2d size = spec.area.max - spec.area.min;
  // The small epsilon keeps an area that is an exact multiple of the cell from losing its last sample.
  grid.nx = static_cast<int>(std::floor(size.x() / spec.cell + 1e-9)) + 1;
  grid.ny = static_cast<int>(std::floor(size.y() / spec.cell + 1e-9)) + 1;
  grid.heights.assign(static_cast<std::size_t>(grid.nx) * grid.ny, 0.0);
  if (grid.nx < 3 || grid.ny < 3 || !(spec.amplitude > 0.0)) return grid;

  // Two octaves: bumps about 4 cells wide plus detail at 2 cells. The border ramp (up to 4 samples)
  // brings the heights smoothly to 0 so the rough patch joins the flat ground without a step.
  const double ramp = std::clamp((std::min(grid.nx, grid.ny) - 1) / 2, 1, 4);
  double peak = 0.0;
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix) {
      const double coarse = valueNoise(spec.seed, 0, ix / 4.0, iy / 4.0);
      const double fine = valueNoise(spec.seed, 1, ix / 2.0, iy / 2.0);
      const int border = std::min({ix, iy, grid.nx - 1 - ix, grid.ny - 1 - iy});
      const double taper = smoothstep(std::min(1.0, border / ramp));
      const double h = (0.7 * coarse + 0.3 * fine) * taper;
      grid.heights[static_cast<std::size_t>(iy) * grid.nx + ix] = h;
      peak = std::max(peak, h);
    }
  // Scale so the highest sample is exactly the amplitude.
  if (peak > 0.0)
    for (double& h : grid.heights) h *= spec.amplitude / peak;
  return grid;
}

}  // namespace mloco::world
