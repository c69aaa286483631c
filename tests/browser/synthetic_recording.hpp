#pragma once
// A synthetic recording for the replay tests: an ape-like robot of 14 rigid bodies hangs by its right
// hand from branch "b1", swings as a rigid pendulum (analytic small-angle motion), releases the grip
// at `release_time`, flies ballistically (rotating at its release rate) until its lowest point reaches
// the ground, then topples about that point until it lies flat. Shared by the C++ tests and the browser-test
// fixture.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "world/recording.hpp"

namespace mloco::testing {

struct SyntheticApe {
  double duration = 4.0;       ///< [s]
  double release_time = 2.0;   ///< [s]; beyond `duration` for an episode that never lets go
  double frame_rate = 60.0;    ///< [Hz]
  double amplitude = 0.6;      ///< swing amplitude [rad]
  double branch_height = 2.2;  ///< [m]
};

/// The robot's shapes in the hanging frame H (origin at the grip, z up), one entry per body.
struct ApeBodyLayout {
  const char* name;
  world::RecordedShape::Kind kind;
  Eigen::Vector3d size;
  Eigen::Vector3d p_HB;  ///< body origin in H [m]
  world::Colour colour;
};

inline std::vector<ApeBodyLayout> apeLayout() {
  using K = world::RecordedShape::Kind;
  const world::Colour fur{0.45f, 0.33f, 0.25f}, skin{0.80f, 0.62f, 0.50f}, arm{0.55f, 0.42f, 0.32f};
  return {
      {"right_hand", K::Sphere, {0.045, 0, 0}, {0, 0, 0}, skin},
      {"right_forearm", K::Cylinder, {0.035, 0.25, 0}, {0, 0, -0.15}, arm},
      {"right_upper_arm", K::Cylinder, {0.04, 0.25, 0}, {0, 0, -0.42}, arm},
      {"trunk", K::Box, {0.18, 0.34, 0.42}, {0, 0.21, -0.76}, fur},
      {"head", K::Sphere, {0.1, 0, 0}, {0, 0.21, -0.44}, skin},
      {"left_upper_arm", K::Cylinder, {0.04, 0.25, 0}, {0, 0.42, -0.68}, arm},
      {"left_forearm", K::Cylinder, {0.035, 0.25, 0}, {0, 0.42, -0.93}, arm},
      {"left_hand", K::Sphere, {0.045, 0, 0}, {0, 0.42, -1.08}, skin},
      {"right_thigh", K::Cylinder, {0.05, 0.28, 0}, {0, 0.13, -1.12}, fur},
      {"right_shank", K::Cylinder, {0.045, 0.28, 0}, {0, 0.13, -1.41}, arm},
      {"left_thigh", K::Cylinder, {0.05, 0.28, 0}, {0, 0.29, -1.12}, fur},
      {"left_shank", K::Cylinder, {0.045, 0.28, 0}, {0, 0.29, -1.41}, arm},
      {"right_foot", K::Box, {0.16, 0.08, 0.04}, {0.04, 0.13, -1.57}, skin},
      {"left_foot", K::Box, {0.16, 0.08, 0.04}, {0.04, 0.29, -1.57}, skin},
  };
}

inline world::Recording syntheticApe(const SyntheticApe& p = {}) {
  world::Recording r;
  r.frame_rate = p.frame_rate;
  r.robot_name = "synthetic_ape";
  r.world_name = "test_forest";
  auto& s = r.scene;
  s.ground_height = 0.0;
  s.branches.push_back({"b1", {0.0, 0.0, p.branch_height}, Eigen::Vector3d::UnitY(), 1.2, 0.025});
  s.branches.push_back({"b2", {0.8, 0.0, p.branch_height}, Eigen::Vector3d::UnitY(), 1.2, 0.025});
  s.water.push_back({"river", world::WaterSpec::Kind::Water, world::Rect{{1.6, -1.5}, {2.6, 1.5}}, 0.5});
  s.boxes.push_back({"step", world::RecordedBox::Kind::Patch, {-1.2, 0.0, 0.05}, {0.6, 1.0, 0.1}, 0.0});
  world::RecordedHeightfield hf;
  hf.name = "rough";
  hf.nx = 6;
  hf.ny = 5;
  hf.cell = 0.2;
  hf.origin = {-2.6, -0.4};
  for (int iy = 0; iy < hf.ny; ++iy)
    for (int ix = 0; ix < hf.nx; ++ix)
      hf.heights.push_back(0.04f * static_cast<float>((ix * 7 + iy * 3) % 5) / 4.0f);
  s.heightfields.push_back(hf);

  const auto layout = apeLayout();
  for (const auto& l : layout) {
    world::RecordedBody body;
    body.name = l.name;
    world::RecordedShape shape;
    shape.kind = l.kind;
    shape.size = l.size;
    shape.colour = l.colour;
    body.shapes.push_back(shape);
    r.bodies.push_back(body);
  }
  r.marker_names = {"grip", "com", "left_foot"};
  const Eigen::Vector3d com_H(0.0, 0.21, -0.85);
  const std::vector<Eigen::Vector3d> markers_H{{0, 0, 0}, com_H, {0.04, 0.29, -1.59}};

  const Eigen::Vector3d grip(0.0, 0.0, p.branch_height);
  const double omega = std::sqrt(9.81 / com_H.norm());
  const auto swing = [&](double t) { return p.amplitude * std::cos(omega * t); };
  const auto swingRate = [&](double t) { return -p.amplitude * omega * std::sin(omega * t); };
  const auto rotation = [](double theta) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()));
  };

  // State at release: the COM's position and velocity and the swing angle and rate.
  const double tr = p.release_time;
  const double theta_r = swing(tr), rate_r = swingRate(tr);
  const Eigen::Vector3d com_r = grip + rotation(theta_r) * com_H;
  const Eigen::Vector3d com_v = Eigen::Vector3d::UnitY().cross(rotation(theta_r) * com_H) * rate_r;
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);

  // Where body origins and markers are in W for swing angle theta and COM c.
  const auto place = [&](double theta, const Eigen::Vector3d& c, const Eigen::Vector3d& p_H) {
    return Eigen::Vector3d(c + rotation(theta) * (p_H - com_H));
  };
  world::Recorder recorder(r);
  recorder.addEvent(0.0, world::EventKind::Grasp, "right_hand grasps b1");
  recorder.setMode(0.0, "brachiation");
  bool released = false, landed = false;
  double theta_land = 0.0, t_land = 0.0;
  Eigen::Vector3d com_land = Eigen::Vector3d::Zero(), pivot = Eigen::Vector3d::Zero();
  const double step = 0.001;
  for (long k = 0; k * step <= p.duration + 1e-12; ++k) {
    const double t = k * step;
    double theta;
    Eigen::Vector3d c;
    if (t < tr) {
      theta = swing(t);
      c = grip + rotation(theta) * com_H;
    } else {
      if (!released) {
        released = true;
        recorder.addEvent(t, world::EventKind::Release, "right_hand releases b1");
        recorder.setMode(t, "falling");
      }
      if (landed) {
        // Topple about the contact point with the angular acceleration of a rod pivoting at its end.
        const double dt = t - t_land;
        const double side = theta_land >= 0.0 ? 1.0 : -1.0;
        const double turn = std::min(M_PI / 2 - std::abs(theta_land), 0.5 * 12.0 * dt * dt);
        theta = theta_land + side * turn;
        c = pivot + rotation(side * turn) * (com_land - pivot);
      } else {
        const double dt = t - tr;
        theta = theta_r + rate_r * dt;
        c = com_r + com_v * dt + 0.5 * gravity * dt * dt;
        double lowest = 1e9;
        Eigen::Vector3d lowest_point = Eigen::Vector3d::Zero();
        for (const auto& l : layout) {
          const Eigen::Vector3d q = place(theta, c, l.p_HB);
          if (q.z() - 0.05 < lowest) lowest = q.z() - 0.05, lowest_point = q;
        }
        if (lowest <= s.ground_height) {
          landed = true;
          theta_land = theta;
          t_land = t;
          com_land = c;
          pivot = lowest_point;
          recorder.addEvent(t, world::EventKind::Fall, "robot hit the ground");
          recorder.setMode(t, "fallen");
        }
      }
    }
    if (!recorder.due(t)) continue;
    std::vector<world::Pose> poses;
    for (const auto& l : layout) poses.push_back({place(theta, c, l.p_HB), rotation(theta)});
    std::vector<Eigen::Vector3d> markers;
    for (const auto& m : markers_H) markers.push_back(place(theta, c, m));
    recorder.addFrame(t, poses, markers);
  }
  return recorder.recording();
}

/// A long run for the follow-camera tests: the ape's bodies, upright with its feet on the ground,
/// travel `distance` along +x at constant speed, bobbing `bob` up and down and swaying `sway`
/// sideways at `step_rate` (an integer number of cycles per second, so a one-second moving average
/// removes them). Mode "biped" for the first half of the time, then "quadruped". The way passes a
/// patch (a box 0.1 m high, x 3-4 m) and between two walls (x 6-7 m).
struct SyntheticWalker {
  double distance = 10.0;    ///< [m]
  double speed = 0.5;        ///< [m/s]
  double frame_rate = 30.0;  ///< [Hz]
  double bob = 0.02;         ///< [m]
  double sway = 0.03;        ///< [m]
  double step_rate = 2.0;    ///< [Hz]
};

inline world::Recording syntheticWalker(const SyntheticWalker& p = {}) {
  world::Recording r;
  r.frame_rate = p.frame_rate;
  r.robot_name = "synthetic_ape";
  r.world_name = "test_walk";
  auto& s = r.scene;
  s.ground_height = 0.0;
  s.boxes.push_back({"patch", world::RecordedBox::Kind::Patch, {3.5, 0.0, 0.05}, {1.0, 2.0, 0.1}, 0.0});
  s.boxes.push_back({"wall_left", world::RecordedBox::Kind::Wall, {6.5, 0.75, 0.75}, {1.0, 0.1, 1.5}, 0.0});
  s.boxes.push_back({"wall_right", world::RecordedBox::Kind::Wall, {6.5, -0.75, 0.75}, {1.0, 0.1, 1.5}, 0.0});
  const auto layout = apeLayout();
  for (const auto& l : layout) {
    world::RecordedBody body;
    body.name = l.name;
    world::RecordedShape shape;
    shape.kind = l.kind;
    shape.size = l.size;
    shape.colour = l.colour;
    body.shapes.push_back(shape);
    r.bodies.push_back(body);
  }
  r.marker_names = {"com"};
  // Standing: the hanging layout lifted so that the feet's soles touch the ground, centred on y = 0.
  const Eigen::Vector3d lift(0.0, -0.21, 1.59);
  const double duration = p.distance / p.speed;
  world::Recorder recorder(r);
  recorder.setMode(0.0, "biped");
  bool switched = false;
  for (long k = 0; k * 0.001 <= duration + 1e-12; ++k) {
    const double t = k * 0.001;
    if (!switched && t >= duration / 2) {
      recorder.setMode(t, "quadruped");
      switched = true;
    }
    if (!recorder.due(t)) continue;
    const double phase = 2 * M_PI * p.step_rate * t;
    const Eigen::Vector3d shift(p.speed * t, p.sway * std::sin(phase), p.bob * std::sin(2 * phase));
    std::vector<world::Pose> poses;
    for (const auto& l : layout) poses.push_back({l.p_HB + lift + shift, Eigen::Quaterniond::Identity()});
    recorder.addFrame(t, poses, {Eigen::Vector3d(0.0, 0.0, 0.85) + shift});
  }
  return recorder.recording();
}

}  // namespace mloco::testing
