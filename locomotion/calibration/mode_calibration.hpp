#pragma once
// Mode models measured from the controllers (`mloco calibrate`): each ground mode walks standard
// terrain patches (flat ground, rough ground, ramps of growing grade, steps of growing height, the
// narrowest passage walked through (from the designed footprint down), a turn on the spot) over seeded variations of the robot and
// the ground; the branch mode learns gaps of growing spacing. The figures become the planner's mode
// models (planner::ModeModel), each with the runs behind it. The patches are built here from the
// model and the mode's designed footprint, never from a world under test (docs/calibration.md).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planner/mode_models.hpp"
#include "robots/robot_model.hpp"

namespace mloco::locomotion::calibration {

/// One measured figure and the runs behind it.
struct Measure {
  double value = 0.0;
  int runs = 0;       ///< episodes run for it
  int succeeded = 0;  ///< of which reached their goal
  std::string note;   ///< how it was measured, in words (e.g. "10 deg: 3/3, 15 deg: 1/3")
  bool measured() const { return runs > 0; }
};

struct GroundCalibration {
  std::string mode;
  Measure flat_speed;   ///< [m/s] steady speed on flat ground (median of the runs that reached)
  Measure rough_speed;  ///< [m/s] across a standard rough patch (0 when most runs fail)
  Measure turn_rate;    ///< [rad/s] half a turn on the spot
  Measure max_slope;    ///< [rad] largest grade walked up and down by most runs
  Measure max_step;     ///< [m] largest step walked up and down by most runs
  Measure passage;      ///< [m] the narrowest passage walked through (0: none of those tried)
};

struct BranchCalibration {
  std::string style;               ///< the brachiation style measured ("sidehand", "overhand")
  Measure reach;                   ///< [m] largest spacing learned and caught
  Measure gap_time;                ///< [s] per gap from hanging still: swing-up + locomotion (median)
  Measure trials;                  ///< learning trials per gap (median)
  Measure speed;                   ///< [m/s] spacing / gap time (median of the caught gaps)
  double max_branch_radius = 0.0;  ///< [m] of the hook (geometry)
};

/// A change of mode as the planner names it, measured by its transition controller.
struct TransitionCalibration {
  std::string from, to;  ///< planner modes
  Measure time;          ///< [s] median duration of the runs that succeeded
};

struct Calibration {
  std::vector<GroundCalibration> ground;
  std::vector<BranchCalibration> branch;
  std::vector<TransitionCalibration> transitions;
  /// [m] branch heights the robot gets onto from standing below them (most runs); value 0 = none.
  Measure grasp_min, grasp_max;
  int episodes = 0;  ///< simulated episodes and trials in all
};

struct CalibrationOptions {
  std::string robot;        ///< URDF file of the robot ("" = the embedded gorilla2)
  int runs = 5;             ///< seeded variations per patch (>= 1)
  std::uint32_t seed = 1;   ///< first seed of the variations
  bool quick = false;       ///< shorter walks and fewer grades (tests)
  bool brachiation = true;  ///< measure the branch mode (minutes)
  bool transitions = true;  ///< measure the grasp-height range and the planner's changes of mode
  bool passage_only = false;  ///< ground modes: the narrowest passage only
  std::vector<std::string> modes{"biped", "quadruped"};
  /// Called before each episode with what it measures.
  std::function<void(const std::string& what)> progress;
};

/// Runs every probe; InputError for a bad option.
Calibration calibrate(const CalibrationOptions& options);

/// The planner's modes file for `base` (footprints, margins, transitions kept) with every measured
/// figure of `calibration` written in, and a comment per figure with its runs.
std::string toModesYaml(const Calibration& calibration, const planner::ModeSet& base,
                        const std::string& command);

/// `base` with the measured figures in (what toModesYaml writes, parsed back).
planner::ModeSet apply(const Calibration& calibration, const planner::ModeSet& base);

}  // namespace mloco::locomotion::calibration
