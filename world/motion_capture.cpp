#include "world/motion_capture.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mloco::world {

MotionCapture::MotionCapture(std::vector<Marker> markers, double rate, double noise, std::uint32_t seed)
    : markers_(std::move(markers)), rate_(rate), noise_(noise), seed_(seed) {
  if (!(rate_ > 0.0)) throw core::Error(core::ExitCode::Usage, "motion capture rate must be > 0");
  if (!(noise_ >= 0.0)) throw core::Error(core::ExitCode::Usage, "motion capture noise must be >= 0");
}

int MotionCapture::markerIndex(const std::string& name) const {
  for (std::size_t i = 0; i < markers_.size(); ++i)
    if (markers_[i].name == name) return static_cast<int>(i);
  return -1;
}

bool MotionCapture::update(const World& world) {
  // Half a step of tolerance so that a frame lands on the step nearest its nominal time.
  const double due = static_cast<double>(next_sample_) / rate_;
  if (world.time() + 0.5 * world.timestep() < due) return false;
  MocapFrame frame;
  frame.time = world.time();
  frame.positions.reserve(markers_.size());
  std::mt19937 rng(seed_ * 2654435761u + static_cast<std::uint32_t>(next_sample_));
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (const auto& m : markers_) {
    const BodyState s = world.bodyState(m.body);
    Eigen::Vector3d p = s.position + s.orientation * m.point_B;
    if (noise_ > 0.0)
      for (int k = 0; k < 3; ++k) p[k] += noise_ * gauss(rng);
    frame.positions.push_back(p);
  }
  frames_.push_back(std::move(frame));
  ++next_sample_;
  return true;
}

void MotionCapture::reset(double time) {
  frames_.clear();
  next_sample_ = static_cast<long>(std::ceil(time * rate_ - 1e-9));
}

}  // namespace mloco::world
