#include "robots/episode_recording.hpp"

#include "robots/robot_semantics.hpp"
#include "world/rough_terrain.hpp"

namespace mloco::robots {
namespace {

world::RecordedShape toRecorded(const Shape& s, const world::Colour& colour) {
  world::RecordedShape r;
  r.kind = s.kind == Shape::Box        ? world::RecordedShape::Kind::Box
           : s.kind == Shape::Cylinder ? world::RecordedShape::Kind::Cylinder
                                       : world::RecordedShape::Kind::Sphere;
  r.size = s.size;
  r.X_BS.position = s.pose.translation();
  r.X_BS.orientation = Eigen::Quaterniond(s.pose.rotation());
  r.colour = colour;
  return r;
}

/// Per link: 0 left, 1 right, -1 neither: the links a side's role joints move (robot semantics).
std::vector<int> sideOfLinks(const RobotModel& model) {
  std::vector<int> side(model.links().size(), -1);
  for (Side s : {Side::Left, Side::Right})
    for (int r = 0; r < kJointRoleCount; ++r) {
      const int q = model.semantics().q(s, static_cast<JointRole>(r));
      if (q < 0) continue;
      std::vector<int> stack{model.joints()[model.movableJoints()[q]].child_link};
      while (!stack.empty()) {
        const int l = stack.back();
        stack.pop_back();
        side[l] = sideIndex(s);
        for (int j : model.links()[l].child_joints) stack.push_back(model.joints()[j].child_link);
      }
    }
  return side;
}

/// Left side bluish, right side reddish, trunk and head grey: a viewer tells the hands apart.
world::Colour colourFor(int side) {
  if (side == 0) return {0.30f, 0.45f, 0.80f};
  if (side == 1) return {0.80f, 0.35f, 0.30f};
  return {0.55f, 0.55f, 0.55f};
}

}  // namespace

world::Recording recordingHeader(const RobotSimulation& sim, double frame_rate) {
  world::Recording r;
  r.frame_rate = frame_rate;
  const RobotModel& model = sim.model();
  const world::WorldSpec& spec = sim.world().spec();
  r.robot_name = model.name();
  r.world_name = spec.name;
  r.scene = world::sceneFromWorld(spec);
  for (const auto& rough : spec.rough) {
    const world::HeightGrid grid = world::makeRoughHeights(rough);
    world::RecordedHeightfield hf;
    hf.name = rough.name;
    hf.nx = grid.nx;
    hf.ny = grid.ny;
    hf.cell = grid.cell;
    hf.origin = grid.origin;
    for (double h : grid.heights) hf.heights.push_back(static_cast<float>(h + spec.ground.height));
    r.scene.heightfields.push_back(std::move(hf));
  }
  const std::vector<int> sides = sideOfLinks(model);
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    world::RecordedBody body;
    body.name = link.name;
    const auto& shapes = link.visuals.empty() ? link.collisions : link.visuals;
    for (const auto& s : shapes) body.shapes.push_back(toRecorded(s, colourFor(sides[l])));
    r.bodies.push_back(std::move(body));
  }
  for (const auto& m : sim.mocap().markers()) r.marker_names.push_back(m.name);
  return r;
}

void recordFrameIfDue(world::Recorder& recorder, const RobotSimulation& sim) {
  if (!recorder.due(sim.time())) return;
  std::vector<world::Pose> poses;
  for (const auto& X : sim.robot().linkPoses())
    poses.push_back({X.translation(), Eigen::Quaterniond(X.rotation())});
  // Markers as the tracker last saw them (at 60 Hz they coincide with recorder frames); before its
  // first sample of an episode (or of a restored trial) where they really are, not at the origin.
  std::vector<Eigen::Vector3d> markers;
  if (const auto* frame = sim.mocap().latest()) {
    markers = frame->positions;
  } else {
    for (const auto& m : sim.mocap().markers()) {
      const world::BodyState b = sim.world().bodyState(m.body);
      markers.push_back(b.position + b.orientation * m.point_B);
    }
  }
  markers.resize(sim.mocap().markers().size(), Eigen::Vector3d::Zero());
  recorder.addFrame(sim.time(), poses, markers);
}

void attachRecorder(RobotSimulation& sim, world::Recorder& recorder) {
  recordFrameIfDue(recorder, sim);
  // Grasps and releases become events, whoever caused them.
  std::vector<int> held;
  for (int g = 0; g < sim.world().gripperCount(); ++g) held.push_back(sim.world().heldBranch(g));
  sim.setObserver([&recorder, held](const RobotSimulation& s) mutable {
    for (int g = 0; g < s.world().gripperCount(); ++g) {
      const int now = s.world().heldBranch(g);
      if (now == held[g]) continue;
      const std::string& gripper = s.world().gripperName(g);
      if (now >= 0)
        recorder.addEvent(s.time(), world::EventKind::Grasp,
                          gripper + " grasps " + s.world().spec().branches[now].name);
      else
        recorder.addEvent(s.time(), world::EventKind::Release,
                          gripper + " releases " + s.world().spec().branches[held[g]].name);
      held[g] = now;
    }
    recordFrameIfDue(recorder, s);
  });
}

}  // namespace mloco::robots
