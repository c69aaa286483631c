#pragma once
// A stroboscopic picture of a recording (like the paper's Figures 16, 20, 21): the robot drawn at
// evenly spaced instants over one orthographic view, later instants darker, over the ground, water,
// boxes, heightfield profiles and branches; marker paths as thin lines; below it a time bar with the
// instants, the locomotion modes and the events. PNG or SVG by the output's extension.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "apps/plot.hpp"
#include "world/recording.hpp"

namespace mloco::apps {

/// Side: looking along +y, x to the right, z up. Front: looking along -x (at the robot's front),
/// y to the right, z up.
enum class StrobeView { Side, Front };

/// The front view's crop along its viewing direction x [m]: a world feature (box, wall, ramp,
/// branch, water, heightfield sample) is drawn only if its x extent comes within this distance of the
/// robot's x extent (body origins widened by the shapes' reach) at one of the drawn instants, so the
/// walls of a passage passed long before or after do not stand beside the robot. The ground is drawn
/// whole, and the picture's data box leaves out what is cropped. The side view draws everything.
constexpr double kStrobeFrontBand = 0.5;

/// "side" or "front"; throws core::InputError("", "--view", reason) otherwise.
StrobeView parseStrobeView(const std::string& name);

struct StrobeOptions {
  StrobeView view = StrobeView::Side;
  int instants = 10;  ///< how many instants to draw (>= 1)
  int width = 1200;   ///< [px]
  int height = 860;   ///< [px]
};

/// Indices of the frames drawn: `instants` frames evenly spaced in time from the first to the last
/// (fewer if the recording has fewer frames). Throws core::InputError for a recording without frames.
std::vector<std::size_t> strobeFrames(const world::Recording& recording, int instants);

/// Where a point of W lands in the picture [px] (the same layout renderStrobe uses).
Eigen::Vector2d strobePixel(const world::Recording& recording, const StrobeOptions& options,
                            const Eigen::Vector3d& p_W);

std::string renderStrobe(const world::Recording& recording, const StrobeOptions& options, ImageFormat format);
/// Renders and writes atomically to `path` (.png or .svg).
void writeStrobe(const world::Recording& recording, const StrobeOptions& options, const std::string& path);

}  // namespace mloco::apps
