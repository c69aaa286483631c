#pragma once
// A recorded episode as a plain value (no ODE types): the world's static geometry, the robot's bodies
// and their shapes, every body's pose at a fixed rate, named marker points, timed events and the
// locomotion-mode timeline. Stored as the binary format of docs/recording-format.md; read back with
// full validation so that a corrupt or truncated file is a core::InputError naming file and reason.
// Lengths [m], times [s], frame W is REP-103 (x forward, y left, z up).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "world/world_spec.hpp"

namespace mloco::world {

/// Pose of a frame in W (or of a shape in its body frame): position [m] and unit quaternion.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// RGB colour, components in [0, 1].
struct Colour {
  float r = 0.6f;
  float g = 0.6f;
  float b = 0.6f;
};

/// A box of static geometry (raised patch, wall, block of land, ramp slab): centre, full extents, yaw
/// about z, then pitch about the box's own y axis: orientation Rz(yaw) * Ry(pitch).
struct RecordedBox {
  enum class Kind : std::uint8_t { Patch = 0, Wall = 1, Land = 2, Ramp = 3 };
  std::string name;
  Kind kind = Kind::Patch;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m] in W
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< full extents along the box axes [m]
  double yaw = 0.0;                                  ///< rotation about z [rad]
  double pitch = 0.0;                                ///< then about the box's y axis [rad]
};

/// A region of the ground plane without support: water or a gap, `depth` below the ground.
struct RecordedWater {
  std::string name;
  WaterSpec::Kind kind = WaterSpec::Kind::Water;
  Rect area;
  double depth = 1.0;  ///< [m]
};

/// A heightfield: heights[iy * nx + ix] is the surface height [m] in W at
/// (origin.x + ix * cell, origin.y + iy * cell).
struct RecordedHeightfield {
  std::string name;
  int nx = 0;
  int ny = 0;
  double cell = 0.1;                                 ///< [m]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< [m]
  std::vector<float> heights;                        ///< [m], nx * ny values
};

/// A branch: a cylinder in W.
struct RecordedBranch {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();      ///< [m]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  ///< unit axis
  double length = 1.0;                                   ///< [m]
  double radius = 0.02;                                  ///< [m]
};

/// The world's static geometry.
struct RecordedScene {
  bool ground_enabled = true;
  double ground_height = 0.0;  ///< [m]
  std::vector<RecordedBox> boxes;
  std::vector<RecordedWater> water;
  std::vector<RecordedHeightfield> heightfields;
  std::vector<RecordedBranch> branches;
};

/// One visual shape of a robot body, placed by X_BS in the body frame B.
struct RecordedShape {
  enum class Kind : std::uint8_t { Box = 0, Cylinder = 1, Sphere = 2 };
  Kind kind = Kind::Box;
  /// Box: full extents (x, y, z). Cylinder: (radius, length along the shape's z, unused).
  /// Sphere: (radius, unused, unused). [m]
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.1);
  Pose X_BS;
  Colour colour;
};

/// A rigid body of the robot (one URDF link) and its shapes.
struct RecordedBody {
  std::string name;  ///< link name
  std::vector<RecordedShape> shapes;
};

/// Poses of every body and positions of every marker at one instant.
struct RecordingFrame {
  double time = 0.0;                     ///< [s]
  std::vector<Pose> bodies;              ///< X_WB, in the order of Recording::bodies
  std::vector<Eigen::Vector3d> markers;  ///< [m] in W, in the order of Recording::marker_names
};

enum class EventKind : std::uint8_t {
  Grasp = 0,
  Release = 1,
  ModeChange = 2,
  Fall = 3,
  Diverged = 4,
  Note = 5,
};

/// "grasp", "release", "mode_change", "fall", "diverged", "note".
const char* eventKindName(EventKind kind);

struct RecordedEvent {
  double time = 0.0;  ///< [s]
  EventKind kind = EventKind::Note;
  std::string text;
};

/// From `time` on, the robot is in locomotion mode `mode` (until the next entry).
struct ModeEntry {
  double time = 0.0;  ///< [s]
  std::string mode;
};

struct Recording {
  double frame_rate = 60.0;  ///< frames per second the recorder aimed at [Hz]
  std::string robot_name;
  std::string world_name;
  RecordedScene scene;
  std::vector<RecordedBody> bodies;
  std::vector<std::string> marker_names;
  std::vector<RecordingFrame> frames;  ///< strictly increasing times
  std::vector<RecordedEvent> events;   ///< non-decreasing times
  std::vector<ModeEntry> modes;        ///< non-decreasing times

  /// Time of the first and last frame [s] (0 without frames).
  double startTime() const { return frames.empty() ? 0.0 : frames.front().time; }
  double endTime() const { return frames.empty() ? 0.0 : frames.back().time; }
  /// Index of the body / marker with this name, or -1.
  int findBody(const std::string& name) const;
  int findMarker(const std::string& name) const;
  /// The mode in force at time t [s], or "" before the first entry.
  std::string modeAt(double t) const;
};

/// Static geometry of a world: ground, patches, walls, water and branches. Rough patches are left to
/// the caller, who knows the built terrain's heights (add them to `heightfields`).
RecordedScene sceneFromWorld(const WorldSpec& spec);

/// Writes `recording` to `path` (docs/recording-format.md) with core::writeOutputFile: into a
/// temporary file beside it, renamed over `path` only when complete; only a regular file is replaced. Throws
/// core::InputError if the recording is inconsistent (frame sizes, times, non-finite values) or the file
/// cannot be written.
void writeRecording(const Recording& recording, const std::string& path);

/// Reads and validates a recording. Throws core::InputError (file, section, reason) for a missing,
/// truncated, corrupt (checksum) or inconsistent file, one that is not a regular file, one larger
/// than core::limits().recording_bytes, and names that are not valid UTF-8.
Recording readRecording(const std::string& path);

/// Encodes / decodes the byte image of a recording; `source` names the input in error messages.
std::string encodeRecording(const Recording& recording);
Recording decodeRecording(const std::string& bytes, const std::string& source);

/// Checks the invariants that writeRecording and readRecording rely on; throws InputError(source, ...).
void validateRecording(const Recording& recording, const std::string& source);

/// Same as core::writeOutputFile (core/output_file.hpp), which new code should call directly.
void writeFileAtomically(const std::string& path, const std::string& bytes);

/// Collects a Recording while an episode runs: the simulation loop asks `due(t)` every step and, when
/// true, calls addFrame. Frames aim at t0 + k / frame_rate (t0 = time of the first frame).
class Recorder {
 public:
  /// `header` holds frame rate, names, scene, bodies and marker names; its frames, events and modes
  /// are kept as given (normally empty).
  explicit Recorder(Recording header);

  /// True when a frame is due at simulated time t [s].
  bool due(double t) const;
  /// Appends a frame. Throws core::Error(Internal) if the body or marker count differs from the
  /// header or t does not increase.
  void addFrame(double t, const std::vector<Pose>& X_WB, const std::vector<Eigen::Vector3d>& markers);
  void addEvent(double t, EventKind kind, const std::string& text);
  /// Records a mode entry when `mode` differs from the current one; also logs a mode_change event.
  void setMode(double t, const std::string& mode);

  const Recording& recording() const { return recording_; }
  /// Writes the recording so far (see writeRecording).
  void write(const std::string& path) const { writeRecording(recording_, path); }

 private:
  Recording recording_;
  double first_time_ = 0.0;
};

}  // namespace mloco::world
