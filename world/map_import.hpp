#pragma once
// Importing environment maps from files (docs/map-format.md):
//  - Moving AI grid benchmark maps (`.map`): `.`/`G` ground, `S` rough, `W` water, `T` obstacle,
//    `@`/`O` out of bounds; file row 0 is the top (largest y) row of the map;
//  - raster maps in the manner of ROS map_server: a YAML header naming one PGM image per layer.
// Malformed files throw core::InputError(file, field, reason); missing files ExitCode::MissingFile.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "world/environment_map.hpp"

namespace mloco::world {

/// Reads a Moving AI `.map` file; each cell is `resolution` [m] wide, the map's lower-left corner at
/// `origin` [m]. Ground cells get elevation 0. A header announcing more than `max_cells` cells is
/// refused before anything is allocated; only regular files are read, at most maxFileBytes(max_cells).
/// `stop` is polled per 64 rows of each layer fill, per row read and during the clearance transform.
EnvironmentMap loadMovingAiMap(const std::string& path, double resolution = 1.0,
                               const Eigen::Vector2d& origin = Eigen::Vector2d::Zero(),
                               std::int64_t max_cells = limits::kDefaultMaxCells, const StopFn& stop = {});
/// As loadMovingAiMap, from text; `source` names it in errors.
EnvironmentMap parseMovingAiMap(const std::string& text, const std::string& source, double resolution = 1.0,
                                const Eigen::Vector2d& origin = Eigen::Vector2d::Zero(),
                                std::int64_t max_cells = limits::kDefaultMaxCells, const StopFn& stop = {});
/// Largest map, raster or scenario file read for a cell budget [bytes]: 8 per cell plus 1 MiB.
std::int64_t maxFileBytes(std::int64_t max_cells);

/// Centre [m] of the Moving AI cell (column x, row y counted from the top) of `map`.
Eigen::Vector2d movingAiCellCenter(const EnvironmentMap& map, int x, int y);

/// One problem of a Moving AI scenario file (`.scen`).
struct MovingAiScenario {
  int bucket = 0;
  std::string map;
  int width = 0;
  int height = 0;
  Eigen::Vector2i start{0, 0};  ///< column, row from the top
  Eigen::Vector2i goal{0, 0};
  double optimal_length = 0.0;  ///< in cells, 8-connected, no corner cutting
};
/// Reads a `.scen` file (version 1 or 1.0; tab- or space-separated). Every field is checked, and every
/// start and goal cell lies inside the line's width x height.
std::vector<MovingAiScenario> loadMovingAiScenarios(const std::string& path);

/// Reads a raster map: a YAML header (resolution, origin, layers: name -> image + value mapping) with
/// PGM images (P2 or P5, 8 or 16 bit) resolved relative to the header's folder. Images above
/// `max_cells` pixels are refused from their header.
EnvironmentMap loadRasterMap(const std::string& yaml_path, std::int64_t max_cells = limits::kDefaultMaxCells);

/// Picks the reader by extension: `.map` -> Moving AI (cells of `movingai_resolution` [m]),
/// `.yaml`/`.yml` -> raster (its header fixes the resolution).
/// `stop` is polled while a `.map` is read and while the map's clearance layer is computed (Cancelled).
EnvironmentMap loadMapFile(const std::string& path, std::int64_t max_cells = limits::kDefaultMaxCells,
                           double movingai_resolution = 1.0, const StopFn& stop = {});

/// A PGM image: width x height samples, row 0 at the top.
struct PgmImage {
  int width = 0;
  int height = 0;
  int max_value = 255;
  std::vector<int> pixels;  ///< row-major
};
/// Reads a P2/P5 PGM image; errors name `path`. More than `max_pixels` pixels are refused from the header.
PgmImage loadPgm(const std::string& path, std::int64_t max_pixels = limits::kDefaultMaxCells);
/// Writes a P5 PGM (max_value <= 255: 8 bit, else 16 bit big-endian).
void writePgm(const std::string& path, const PgmImage& image);

}  // namespace mloco::world
