// `mloco info [--robot FILE] [--json]`: what a robot model holds - links with masses, joints with
// axes and limits, and totals (counts, bodies after merging fixed joints, mass, standing height).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/command.hpp"
#include "robots/robot_model.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::apps {
namespace {

struct InfoOptions {
  std::string robot;  ///< empty: the embedded gorilla2 model
  bool json = false;
};

// JSON has no infinity: unbounded limits are written as null.
nlohmann::json limitJson(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string limitText(double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

std::string axisText(const Eigen::Vector3d& a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g %.3g %.3g", a.x() + 0.0, a.y() + 0.0, a.z() + 0.0);
  return buffer;
}

/// Movable joints with a motor (a passive joint, URDF effort="0", has none).
int actuatedJoints(const robots::RobotModel& model) {
  int n = 0;
  for (int j : model.movableJoints()) n += model.joints()[j].actuated ? 1 : 0;
  return n;
}

nlohmann::json toJson(const robots::RobotModel& model) {
  nlohmann::json out;
  out["name"] = model.name();
  out["source"] = model.source();
  for (const auto& link : model.links()) {
    out["links"].push_back({{"name", link.name},
                            {"mass", link.inertial.mass},
                            {"body", model.bodies()[model.bodyOfLink(model.linkIndex(link.name))].name},
                            {"collision_shapes", link.collisions.size()}});
  }
  for (const auto& joint : model.joints()) {
    nlohmann::json j = {{"name", joint.name},
                        {"type", robots::jointTypeName(joint.type)},
                        {"parent", model.links()[joint.parent_link].name},
                        {"child", model.links()[joint.child_link].name}};
    if (joint.type != robots::JointType::Fixed) {
      j["axis"] = {joint.axis.x(), joint.axis.y(), joint.axis.z()};
      j["lower"] = limitJson(joint.lower);
      j["upper"] = limitJson(joint.upper);
      j["actuated"] = joint.actuated;
      j["effort"] = joint.effort;
      j["velocity"] = joint.velocity;
      j["damping"] = joint.damping;
    }
    out["joints"].push_back(j);
  }
  out["totals"] = {{"links", model.links().size()},
                   {"joints", model.joints().size()},
                   {"movable_joints", model.dof()},
                   {"actuated_joints", actuatedJoints(model)},
                   {"bodies", model.bodies().size()},
                   {"total_mass", model.totalMass()},
                   {"standing_height", model.standingHeight()}};
  const robots::RobotSemantics& sem = model.semantics();
  out["semantics"] = sem.source();
  nlohmann::json hooks = nlohmann::json::object();
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    if (sem.find(robots::EndEffectorKind::Hook, side))
      hooks[robots::sideName(side)] = {{"arm_length", sem.armLength(model, side)},
                                       {"graspable_radius", sem.graspableRadius(model, side)}};
  out["hooks"] = hooks;
  return out;
}

void printTable(const robots::RobotModel& model) {
  std::printf("robot %s (%s)\n\n", model.name().c_str(), model.source().c_str());
  std::printf("%-24s %9s  %s\n", "link", "mass[kg]", "body");
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const auto& link = model.links()[l];
    std::printf("%-24s %9.3f  %s\n", link.name.c_str(), link.inertial.mass,
                model.bodies()[model.bodyOfLink(static_cast<int>(l))].name.c_str());
  }
  std::printf("\n%-24s %-10s %-14s %8s %8s %9s %9s\n", "joint", "type", "axis", "lower", "upper", "effort",
              "velocity");
  for (const auto& joint : model.joints()) {
    if (joint.type == robots::JointType::Fixed) {
      std::printf("%-24s %-10s\n", joint.name.c_str(), "fixed");
      continue;
    }
    std::printf("%-24s %-10s %-14s %8s %8s %9.2f %9.2f%s\n", joint.name.c_str(),
                robots::jointTypeName(joint.type), axisText(joint.axis).c_str(),
                limitText(joint.lower).c_str(), limitText(joint.upper).c_str(), joint.effort, joint.velocity,
                joint.actuated ? "" : "  passive");
  }
  std::printf("\nunits: limits [rad] or [m], effort [N m] or [N], velocity [rad/s] or [m/s]\n");
  std::printf("links %zu, joints %zu, movable joints %d, actuated joints %d, bodies after merging %zu\n",
              model.links().size(), model.joints().size(), model.dof(), actuatedJoints(model),
              model.bodies().size());
  std::printf("total mass %.3f kg, standing height %.3f m\n", model.totalMass(), model.standingHeight());
  const robots::RobotSemantics& sem = model.semantics();
  std::printf("semantics %s\n", sem.source().empty() ? "(none)" : sem.source().c_str());
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    if (sem.find(robots::EndEffectorKind::Hook, side))
      std::printf("%s hook: arm length %.3f m, largest graspable branch radius %.4f m\n",
                  robots::sideName(side), sem.armLength(model, side), sem.graspableRadius(model, side));
}

}  // namespace

void addInfoCommand(CLI::App& app, CommandList& commands) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Print a robot model's links, joints, limits, mass and height");
  sub->add_option("--robot", options->robot, "URDF file (default: the embedded gorilla2 model)");
  sub->add_flag("--json", options->json, "Print JSON instead of a table");
  commands.push_back({sub, [options]() {
                        const robots::RobotModel model = options->robot.empty()
                                                             ? robots::defaultRobot()
                                                             : robots::RobotModel::loadFile(options->robot);
                        if (options->json)
                          std::cout << toJson(model).dump(2) << "\n";
                        else
                          printTable(model);
                        return 0;
                      }});
}

}  // namespace mloco::apps
