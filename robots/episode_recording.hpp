#pragma once
// Bridges a RobotSimulation to a world::Recorder: the header (scene incl. rough heightfields, one
// recorded body per link with shapes, the tracker's markers) and one frame per call.
#include "robots/robot_simulation.hpp"
#include "world/recording.hpp"

namespace mloco::robots {

/// A recording header for this simulation at `frame_rate` [Hz].
world::Recording recordingHeader(const RobotSimulation& sim, double frame_rate = 60.0);

/// Adds a frame when one is due (call after every step).
void recordFrameIfDue(world::Recorder& recorder, const RobotSimulation& sim);

/// Records every step of `sim` from now on into `recorder` (sets the simulation's observer).
void attachRecorder(RobotSimulation& sim, world::Recorder& recorder);

}  // namespace mloco::robots
