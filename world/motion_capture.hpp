#pragma once
// A simulated motion-capture system (the paper's 60 Hz video tracker): named marker points fixed on
// bodies, sampled at a fixed rate with Gaussian position noise that depends only on the seed and the frame
// index (so a restored episode sees the same noise).
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "world/world.hpp"

namespace mloco::world {

struct Marker {
  std::string name;
  int body = -1;                                      ///< World body index
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero();  ///< [m] in the body frame
};

/// One tracker frame: every marker's measured position in W [m].
struct MocapFrame {
  double time = 0.0;  ///< [s]
  std::vector<Eigen::Vector3d> positions;
};

class MotionCapture {
 public:
  /// `rate` [Hz], `noise` standard deviation per axis [m].
  MotionCapture(std::vector<Marker> markers, double rate = 60.0, double noise = 0.0, std::uint32_t seed = 1);

  const std::vector<Marker>& markers() const { return markers_; }
  int markerIndex(const std::string& name) const;  ///< -1 when absent
  double rate() const { return rate_; }

  /// Samples when a tracker frame is due at the world's current time; returns true if it did.
  bool update(const World& world);
  const std::vector<MocapFrame>& frames() const { return frames_; }
  const MocapFrame* latest() const { return frames_.empty() ? nullptr : &frames_.back(); }
  /// Forgets the frames and schedules the next one at the first tracker instant >= `time` (after
  /// a world restore).
  void reset(double time);

 private:
  std::vector<Marker> markers_;
  double rate_;
  double noise_;
  std::uint32_t seed_;
  long next_sample_ = 0;  ///< index of the next frame (time = index / rate)
  std::vector<MocapFrame> frames_;
};

}  // namespace mloco::world
