#include "robots/robot_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "core/errors.hpp"
#include "core/limits.hpp"

namespace mloco::robots {
namespace {

const std::string kGorilla = std::string(MLOCO_SOURCE_DIR) + "/robots/gorilla2/gorilla2.urdf";
const std::string kAcrobot = std::string(MLOCO_SOURCE_DIR) + "/robots/acrobot/acrobot.urdf";

const RobotModel& gorilla() {
  static const RobotModel model = RobotModel::loadFile(kGorilla);
  return model;
}

Eigen::Vector3d linkOrigin(const RobotModel& model, const std::vector<Eigen::Isometry3d>& poses,
                           const std::string& link) {
  const int index = model.linkIndex(link);
  EXPECT_GE(index, 0) << link;
  return poses.at(index).translation();
}

std::vector<Eigen::Isometry3d> zeroPoses(const RobotModel& model) {
  return model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
}

void expectValidInertia(const Inertial& inertial, const std::string& what) {
  ASSERT_GT(inertial.mass, 0.0) << what;
  EXPECT_TRUE(inertial.inertia.isApprox(inertial.inertia.transpose(), 1e-12)) << what;
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertial.inertia).eigenvalues();
  EXPECT_GT(m.minCoeff(), 0.0) << what;
  for (int i = 0; i < 3; ++i) EXPECT_LE(m[i], m.sum() - m[i] + 1e-12) << what;
}

TEST(Gorilla2Model, LoadsWithTheDocumentedCounts) {
  const RobotModel& model = gorilla();
  EXPECT_EQ(model.name(), "gorilla2");
  EXPECT_EQ(model.links().size(), 28u);
  EXPECT_EQ(model.joints().size(), 27u);
  EXPECT_EQ(model.dof(), 20);
  EXPECT_EQ(model.bodies().size(), 21u);
  EXPECT_EQ(model.links()[0].name, "base_link");
  for (int j : model.movableJoints()) EXPECT_EQ(model.joints()[j].type, JointType::Revolute);
  for (const char* side : {"l_", "r_"}) {
    for (const char* name :
         {"shoulder_yaw_joint", "shoulder_pitch_joint", "shoulder_roll_joint", "elbow_joint", "gripper_joint",
          "hip_roll_joint", "hip_pitch_joint", "knee_joint", "ankle_pitch_joint", "ankle_roll_joint"}) {
      const std::string joint = std::string(side) + name;
      EXPECT_GE(model.qIndex(joint), 0) << joint;
    }
    for (const char* name : {"gripper", "sole", "hand", "foot", "gripper_finger"})
      EXPECT_GE(model.linkIndex(std::string(side) + name), 0) << side << name;
  }
  EXPECT_THROW(model.qIndex("l_wrist_fixed_joint"), core::Error);
}

TEST(Gorilla2Model, EmbeddedCopyMatchesTheFile) {
  const RobotModel embedded = defaultRobot();
  EXPECT_EQ(embedded.source(), "<gorilla2>");
  EXPECT_EQ(embedded.links().size(), gorilla().links().size());
  EXPECT_DOUBLE_EQ(embedded.totalMass(), gorilla().totalMass());
}

TEST(Gorilla2Model, MassAndHeightMatchTheRealRobot) {
  EXPECT_NEAR(gorilla().totalMass(), 20.0, 0.5);
  EXPECT_NEAR(gorilla().standingHeight(), 1.0, 0.05);
  const Eigen::AlignedBox3d bounds = gorilla().collisionBounds(zeroPoses(gorilla()));
  // The soles are the lowest points, flat on z = -0.45 below the pelvis origin.
  EXPECT_NEAR(bounds.min().z(), -0.45, 1e-9);
  const auto poses = zeroPoses(gorilla());
  EXPECT_NEAR(linkOrigin(gorilla(), poses, "l_sole").z(), -0.45, 1e-9);
  EXPECT_NEAR(linkOrigin(gorilla(), poses, "r_sole").z(), -0.45, 1e-9);
  double body_mass = 0.0;
  for (const Body& body : gorilla().bodies()) body_mass += body.inertial.mass;
  EXPECT_NEAR(body_mass, gorilla().totalMass(), 1e-9);
}

TEST(Gorilla2Model, ArmsAreLongerThanLegs) {
  const auto poses = zeroPoses(gorilla());
  for (const char* side : {"l_", "r_"}) {
    const std::string s(side);
    const double arm =
        (linkOrigin(gorilla(), poses, s + "shoulder_yaw_link") - linkOrigin(gorilla(), poses, s + "gripper"))
            .norm();
    const double leg =
        (linkOrigin(gorilla(), poses, s + "hip_link") - linkOrigin(gorilla(), poses, s + "sole")).norm();
    EXPECT_NEAR(arm, 0.68, 0.02) << side;
    EXPECT_NEAR(leg, 0.43, 0.02) << side;
    EXPECT_GT(arm, 1.3 * leg) << side;
  }
}

TEST(Gorilla2Model, InertiasArePhysical) {
  for (const Link& link : gorilla().links())
    if (link.inertial.mass > 0.0) expectValidInertia(link.inertial, link.name);
  for (const Body& body : gorilla().bodies()) expectValidInertia(body.inertial, body.name);
}

TEST(Gorilla2Model, LimitsAndMotorsAreSet) {
  for (int j : gorilla().movableJoints()) {
    const Joint& joint = gorilla().joints()[j];
    EXPECT_LT(joint.lower, joint.upper) << joint.name;
    EXPECT_GT(joint.effort, 0.0) << joint.name;
    EXPECT_GE(joint.velocity, 5.0) << joint.name;
    EXPECT_LE(joint.velocity, 7.0) << joint.name;
    EXPECT_DOUBLE_EQ(joint.damping, 0.1) << joint.name;
    EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-12) << joint.name;
  }
  const Joint& pitch = gorilla().joints()[gorilla().jointIndex("l_shoulder_pitch_joint")];
  EXPECT_LT(pitch.lower, -M_PI);  // the arm reaches straight overhead
  EXPECT_DOUBLE_EQ(gorilla().joints()[gorilla().jointIndex("r_shoulder_pitch_joint")].effort, 90.0);
  EXPECT_DOUBLE_EQ(gorilla().joints()[gorilla().jointIndex("l_knee_joint")].lower, 0.0);
}

TEST(Gorilla2Model, ForwardKinematicsFollowsTheSignConventions) {
  const RobotModel& model = gorilla();
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(1.0, 2.0, 0.45);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  auto poses = model.linkPoses(X_WRoot, q);
  const Eigen::Vector3d shoulder = linkOrigin(model, poses, "l_shoulder_link");
  EXPECT_TRUE(shoulder.isApprox(Eigen::Vector3d(1.0, 2.155, 0.82), 1e-12));
  EXPECT_TRUE(linkOrigin(model, poses, "l_forearm").isApprox(shoulder - Eigen::Vector3d(0, 0, 0.32), 1e-12));

  q[model.qIndex("l_shoulder_pitch_joint")] = -M_PI;  // arm straight overhead
  poses = model.linkPoses(X_WRoot, q);
  EXPECT_TRUE(linkOrigin(model, poses, "l_gripper").isApprox(shoulder + Eigen::Vector3d(0, 0, 0.68), 1e-9));

  q[model.qIndex("l_shoulder_pitch_joint")] = -M_PI / 2;  // arm forward
  poses = model.linkPoses(X_WRoot, q);
  EXPECT_TRUE(linkOrigin(model, poses, "l_gripper").isApprox(shoulder + Eigen::Vector3d(0.68, 0, 0), 1e-9));

  q.setZero();
  q[model.qIndex("l_elbow_joint")] = M_PI / 2;  // positive elbow flexes the forearm forward
  q[model.qIndex("l_knee_joint")] = M_PI / 2;   // positive knee swings the shank backward
  poses = model.linkPoses(X_WRoot, q);
  const Eigen::Vector3d elbow = linkOrigin(model, poses, "l_forearm");
  EXPECT_TRUE(linkOrigin(model, poses, "l_hand").isApprox(elbow + Eigen::Vector3d(0.28, 0, 0), 1e-9));
  const Eigen::Vector3d knee = linkOrigin(model, poses, "l_shank");
  EXPECT_TRUE(linkOrigin(model, poses, "l_ankle_link").isApprox(knee + Eigen::Vector3d(-0.19, 0, 0), 1e-9));

  q.setZero();
  q[model.qIndex("l_ankle_pitch_joint")] = 0.5;     // positive points the toes down
  q[model.qIndex("l_shoulder_roll_joint")] = 0.5;   // positive moves the left arm outward
  q[model.qIndex("r_shoulder_roll_joint")] = -0.5;  // ... and the right arm, mirrored
  q[model.qIndex("l_shoulder_yaw_joint")] = 0.5;    // positive turns the arm counter-clockwise
  poses = model.linkPoses(X_WRoot, q);
  EXPECT_LT(poses[model.linkIndex("l_sole")].linear().col(0).z(), -0.4);
  EXPECT_GT(linkOrigin(model, poses, "l_gripper").y(), shoulder.y() + 0.25);  // 0.68 sin(0.5) cos(0.5)
  EXPECT_LT(linkOrigin(model, poses, "r_gripper").y(), 2.0 - 0.155 - 0.3);
  EXPECT_GT(poses[model.linkIndex("l_shoulder_link")].linear().col(0).y(), 0.4);

  EXPECT_THROW(model.linkPoses(X_WRoot, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Gorilla2Model, JointFramesInBodiesForTheSimulator) {
  const RobotModel& model = gorilla();
  const int gripper = model.jointIndex("l_gripper_joint");
  const Joint& joint = model.joints()[gripper];
  // The finger hinge sits on the hand, which is merged into the forearm body.
  EXPECT_EQ(model.bodies()[joint.parent_body].name, "l_forearm");
  EXPECT_EQ(model.bodies()[joint.child_body].name, "l_gripper_finger");
  EXPECT_EQ(model.bodies()[joint.child_body].parent_joint, gripper);
  EXPECT_TRUE(
      model.jointFrameInParentBody(gripper).translation().isApprox(Eigen::Vector3d(0.035, 0, -0.31), 1e-12));
  EXPECT_EQ(model.bodyOfLink(model.linkIndex("l_gripper")), joint.parent_body);
  EXPECT_TRUE(model.linkInBody(model.linkIndex("l_gripper"))
                  .translation()
                  .isApprox(Eigen::Vector3d(0, 0, -0.36), 1e-12));
  // Body poses agree with link poses, and each movable joint's parent body precedes its child.
  const auto poses = zeroPoses(model);
  const auto bodies = model.bodyPoses(poses);
  for (std::size_t b = 1; b < model.bodies().size(); ++b) {
    EXPECT_LT(model.bodies()[b].parent_body, static_cast<int>(b));
    EXPECT_TRUE(bodies[b].isApprox(poses[model.bodies()[b].root_link]));
  }
}

// Two links joined by a fixed joint (b rotated 90 deg about z and 1 m along x) plus a revolute child.
const char* kMergeUrdf = R"(<robot name="merge">
  <link name="a"><inertial><mass value="2"/><inertia ixx="1" iyy="2" izz="3" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="b"><inertial><origin xyz="0 0.5 0"/><mass value="1"/><inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bc" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0 0 1"/><axis xyz="0 0 2"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
  <link name="c"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>)";

TEST(RobotModel, MergesFixedLinksIntoOneBody) {
  const RobotModel model = RobotModel::parse(kMergeUrdf, "merge.urdf");
  ASSERT_EQ(model.bodies().size(), 2u);
  const Body& body = model.bodies()[0];
  EXPECT_EQ(body.links, (std::vector<int>{0, 1}));
  EXPECT_NEAR(body.inertial.mass, 3.0, 1e-12);
  // b's COM (0, 0.5, 0) in b is (1 - 0.5, 0, 0) in a; combined COM = (2*0 + 1*0.5) / 3.
  EXPECT_TRUE(body.inertial.com.isApprox(Eigen::Vector3d(0.5 / 3.0, 0, 0), 1e-12));
  // Rotated b: diag(0.2, 0.1, 0.3); parallel axis: a at -1/6 (m 2), b at +1/3 (m 1) along x.
  const double shift = 2.0 / 36.0 + 1.0 / 9.0;
  const Eigen::Matrix3d expected = Eigen::Vector3d(1.2, 2.1 + shift, 3.3 + shift).asDiagonal();
  EXPECT_TRUE(body.inertial.inertia.isApprox(expected, 1e-9)) << body.inertial.inertia;
  EXPECT_TRUE(model.linkInBody(1).translation().isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  // The revolute joint: axis normalised, frame in the parent body = X_Ab * X_bJ.
  const Joint& bc = model.joints()[model.jointIndex("bc")];
  EXPECT_TRUE(bc.axis.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_EQ(bc.parent_body, 0);
  EXPECT_EQ(bc.child_body, 1);
  EXPECT_TRUE(model.jointFrameInParentBody(model.jointIndex("bc"))
                  .translation()
                  .isApprox(Eigen::Vector3d(1, 0, 1), 1e-12));
  EXPECT_NEAR(model.totalMass(), 3.5, 1e-12);
  const Eigen::Vector3d com = model.centreOfMass(zeroPoses(model));
  EXPECT_TRUE(com.isApprox(Eigen::Vector3d((0.5 + 0.5 * 1.0) / 3.5, 0, 0.5 / 3.5), 1e-12));
}

TEST(Acrobot, ThirdPartyModelLoads) {
  const RobotModel model = RobotModel::loadFile(kAcrobot);
  EXPECT_EQ(model.dof(), 2);
  EXPECT_EQ(model.bodies().size(), 3u);
  EXPECT_NEAR(model.totalMass(), 2.0 + model.bodies()[0].inertial.mass, 1e-12);
  for (int j : model.movableJoints()) EXPECT_EQ(model.joints()[j].type, JointType::Continuous);
  // Hanging straight down at q = 0, the elbow is 1 m and the tip 2 m below the shoulder.
  const auto poses = zeroPoses(model);
  const Eigen::Vector3d shoulder = poses[model.joints()[model.movableJoints()[0]].child_link].translation();
  const Eigen::Vector3d elbow = poses[model.joints()[model.movableJoints()[1]].child_link].translation();
  EXPECT_NEAR(shoulder.z() - elbow.z(), 1.0, 1e-12);
  EXPECT_NEAR(model.collisionBounds(poses).min().z(), shoulder.z() - 2.04, 1e-12);  // tip sphere r 0.04
  for (std::size_t b = 1; b < model.bodies().size(); ++b) {
    expectValidInertia(model.bodies()[b].inertial, model.bodies()[b].name);
    EXPECT_NEAR(model.bodies()[b].inertial.mass, 1.0, 1e-12);
    EXPECT_NEAR(model.bodies()[b].inertial.com.norm(), 0.5, 1e-12);  // Spong: lc = 0.5 m
    // Both links are rods along z, the lower one declared with a rotated inertial frame.
    EXPECT_NEAR(model.bodies()[b].inertial.inertia(1, 1), 0.083, 1e-9);
    EXPECT_NEAR(model.bodies()[b].inertial.inertia(2, 2), 0.0002, 1e-9);
  }
}

// ---- bad input: one case each; the message names the file, the field and the reason ----

// A valid one-joint robot with placeholders to break one value at a time.
std::string robot(const std::string& mass = "1", const std::string& box = "0.1 0.1 0.1",
                  const std::string& axis = "0 0 1", const std::string& lower = "-1",
                  const std::string& geometry = "") {
  return R"(<robot name="bad"><link name="arm"><inertial><mass value=")" + mass +
         R"("/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
           <collision><geometry>)" +
         (geometry.empty() ? "<box size=\"" + box + "\"/>" : geometry) +
         R"(</geometry></collision></link>
         <joint name="elbow" type="revolute"><parent link="arm"/><child link="hand"/><axis xyz=")" +
         axis + R"("/><limit lower=")" + lower + R"(" upper="1" effort="10" velocity="5"/></joint>
         <link name="hand"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
         </robot>)";
}

void expectInputError(const std::string& xml, const std::string& field, const std::string& reason) {
  try {
    RobotModel::parse(xml, "bad.urdf");
    FAIL() << "accepted invalid URDF; expected " << field << ": " << reason;
  } catch (const core::InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.code(), core::ExitCode::BadInput);
    EXPECT_EQ(e.file(), "bad.urdf");
    EXPECT_NE(message.find("bad.urdf"), std::string::npos) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
}

TEST(RobotModelBadInput, ValidTemplateLoads) {
  EXPECT_EQ(RobotModel::parse(robot(), "ok.urdf").dof(), 1);
}

TEST(RobotModelBadInput, MalformedXml) {
  expectInputError("<robot name=\"bad\"><link name=\"arm\"></robot>", "xml", "end tag");
}

TEST(RobotModelBadInput, NanMass) {
  expectInputError(robot("nan"), "link 'arm'", "mass [nan] is not a float");
}

TEST(RobotModelBadInput, ZeroMass) {
  expectInputError(robot("0"), "link 'arm' mass", "mass must be positive");
}

TEST(RobotModelBadInput, NegativeMass) {
  expectInputError(robot("-2"), "link 'arm' mass", "mass must be positive (got -2 kg)");
}

TEST(RobotModelBadInput, ZeroJointAxis) {
  expectInputError(robot("1", "0.1 0.1 0.1", "0 0 0"), "joint 'elbow' axis", "axis must be a nonzero vector");
}

TEST(RobotModelBadInput, InvertedLimits) {
  expectInputError(robot("1", "0.1 0.1 0.1", "0 0 1", "2"), "joint 'elbow' limit",
                   "lower must be less than upper (got lower 2, upper 1)");
}

TEST(RobotModelBadInput, NegativeBoxSize) {
  expectInputError(robot("1", "0.1 -0.1 0.1"), "link 'arm' collision box size",
                   "box size must be positive (got -0.1)");
}

TEST(RobotModelBadInput, MeshGeometry) {
  expectInputError(robot("1", "", "0 0 1", "-1", "<mesh filename=\"arm.stl\"/>"), "link 'arm' collision",
                   "mesh geometry not supported; use box/cylinder/sphere");
}

TEST(RobotModelBadInput, MissingFile) {
  const std::string path = std::string(MLOCO_BINARY_DIR) + "/no_such_robot.urdf";
  try {
    RobotModel::loadFile(path);
    FAIL() << "loaded a missing file";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::MissingFile);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(RobotModelBadInput, ImpossibleInertia) {
  std::string xml = robot();
  xml.replace(xml.find("izz=\"0.01\""), 10, "izz=\"0.05\"");
  expectInputError(xml, "link 'arm' inertia", "triangle inequality");
}

TEST(RobotModelBadInput, FloatingJoint) {
  std::string xml = robot();
  xml.replace(xml.find("type=\"revolute\""), 15, "type=\"floating\"");
  expectInputError(xml, "joint 'elbow' type", "joint type 'floating' not supported");
}

TEST(RobotModelBadInput, MasslessMovingBody) {
  std::string xml = robot();
  xml.replace(xml.find("<link name=\"hand\">"), std::string::npos, "<link name=\"hand\"/></robot>");
  expectInputError(xml, "link 'hand' mass", "moving body needs positive mass");
}

// ---- hardening: passive joints, topology, budgets, magnitudes ----

const std::string kLinkBody =
    R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";

std::string link(const std::string& name) {
  return "<link name=\"" + name + "\">" + kLinkBody + "</link>\n";
}

std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& limit = R"(lower="-1" upper="1" effort="5" velocity="2")",
                  const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" +
         child + "\"/><axis xyz=\"0 1 0\"/><limit " + limit + "/>" + extra + "</joint>\n";
}

TEST(RobotModelHardening, PassiveJointWithZeroEffortLoadsUnactuated) {
  const RobotModel model =
      RobotModel::loadFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/acrobot_passive.urdf");
  ASSERT_EQ(model.dof(), 2);
  int actuated = 0;
  for (int j : model.movableJoints()) actuated += model.joints()[j].actuated ? 1 : 0;
  EXPECT_EQ(actuated, 1);
  EXPECT_FALSE(model.joints()[model.jointIndex("shoulder")].actuated);
  EXPECT_TRUE(model.joints()[model.jointIndex("elbow")].actuated);
  EXPECT_TRUE(RobotModel::loadFile(kAcrobot)
                  .joints()[RobotModel::loadFile(kAcrobot).jointIndex("shoulder")]
                  .actuated);
  // velocity 0 is allowed on a passive joint only; a negative effort is still refused.
  EXPECT_NO_THROW(RobotModel::parse(
      "<robot name=\"p\">" + link("a") + link("b") +
          joint("j", "a", "b", R"(lower="-1" upper="1" effort="0" velocity="0")") + "</robot>",
      "p.urdf"));
  expectInputError("<robot name=\"bad\">" + link("a") + link("b") +
                       joint("j", "a", "b", R"(lower="-1" upper="1" effort="5" velocity="0")") + "</robot>",
                   "joint 'j' limit velocity", "velocity must be positive");
  expectInputError("<robot name=\"bad\">" + link("a") + link("b") +
                       joint("j", "a", "b", R"(lower="-1" upper="1" effort="-1" velocity="1")") + "</robot>",
                   "joint 'j' limit effort", "effort must be 0 (a passive joint) or positive");
}

TEST(RobotModelHardening, CyclesSelfParentsAndCutOffLinksAreRefusedByName) {
  expectInputError("<robot name=\"bad\">" + link("base") + link("a") + link("b") + joint("j0", "base", "a") +
                       joint("j1", "a", "b") + joint("j2", "b", "a") + "</robot>",
                   "joint 'j2' child", "link 'a' is reached a second time");
  expectInputError("<robot name=\"bad\">" + link("base") + link("a") + link("x") + link("y") +
                       joint("j0", "base", "a") + joint("jx", "x", "y") + joint("jy", "y", "x") + "</robot>",
                   "link 'x', 'y'", "2 link(s) not connected to the root link 'base'");
  expectInputError("<robot name=\"bad\">" + link("base") + link("a") + link("s") + joint("j0", "base", "a") +
                       joint("js", "s", "s") + "</robot>",
                   "joint 'js' parent", "link 's' is both the parent and the child");
}

TEST(RobotModelHardening, DeepNestingAndLinkBudgetAreRefusedBeforeParsing) {
  std::string deep = "<robot name=\"d\"><link name=\"a\">";
  for (int i = 0; i < 40000; ++i) deep += "<x a='>'>";
  for (int i = 0; i < 40000; ++i) deep += "</x>";
  deep += "</link></robot>";
  const auto start = std::chrono::steady_clock::now();
  expectInputError(deep, "xml", "nested deeper than 64 levels");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // Comments, CDATA and self-closing tags do not count as nesting.
  std::string shallow = "<?xml version=\"1.0\"?><!-- <a><b><c> --><robot name=\"s\">" + link("a");
  for (int i = 0; i < 200; ++i) shallow += "<gazebo reference=\"a\"/><![CDATA[<x><y>]]>";
  EXPECT_NO_THROW(RobotModel::parse(shallow + "</robot>", "s.urdf"));

  std::ostringstream chain;
  chain << "<robot name=\"chain\">";
  for (int i = 0; i < 257; ++i) {
    chain << link("l" + std::to_string(i));
    if (i) chain << joint("j" + std::to_string(i), "l" + std::to_string(i - 1), "l" + std::to_string(i));
  }
  chain << "</robot>";
  expectInputError(chain.str(), "robot", "257 links exceed the budget of 256 links");
}

TEST(RobotModelHardening, LongChainsLoadWithoutRecursion) {
  // 20 000 links would overflow the stack of a recursive loader; this one walks with a stack of its own.
  auto& limits = core::limits();
  const auto saved = limits.links;
  limits.links = 30000;
  std::ostringstream chain;
  chain << "<robot name=\"chain\">";
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    chain << "<link name=\"l" << i << "\">" << kLinkBody << "</link>";
    if (i)
      chain << "<joint name=\"j" << i << "\" type=\"fixed\"><parent link=\"l" << i - 1
            << "\"/><child link=\"l" << i << "\"/></joint>";
  }
  chain << "</robot>";
  const RobotModel model = RobotModel::parse(chain.str(), "chain.urdf");
  limits.links = saved;
  EXPECT_EQ(model.links().size(), static_cast<std::size_t>(n));
  EXPECT_EQ(model.links().back().name, "l" + std::to_string(n - 1));
  EXPECT_EQ(model.bodies().size(), 1u);
  EXPECT_NEAR(model.totalMass(), n, 1e-6);
}

TEST(RobotModelHardening, MagnitudesBeyondThePhysicalRangesAreRefused) {
  expectInputError(robot("1", "0.1 0.1 0.1", "1e308 0 0"), "joint 'elbow' axis", "axis length must be in");
  expectInputError(robot("1", "0.1 0.1 0.1", "1e155 1e155 0"), "joint 'elbow' axis",
                   "axis length must be in");
  expectInputError(robot("1", "0.1 0.1 0.1", "1e-300 0 0"), "joint 'elbow' axis", "axis length must be in");
  EXPECT_NEAR(RobotModel::parse(robot("1", "0.1 0.1 0.1", "0 0 5e5"), "ok.urdf").joints()[0].axis.z(), 1.0,
              1e-15);
  expectInputError(robot("1e-12"), "link 'arm' mass",
                   "mass must be 0 (a frame link) or in [1e-06, 1e+06] kg");
  expectInputError(robot("1e300"), "link 'arm' mass", "mass must be 0 (a frame link) or in");
  expectInputError(robot("1", "1e300 0.1 0.1"), "link 'arm' collision box size",
                   "must be in [1e-06, 1000] m");
  const std::string far =
      "<robot name=\"bad\">" + link("a") + link("b") +
      joint("j", "a", "b", R"(lower="-1" upper="1" effort="5" velocity="2")", "<origin xyz=\"1e300 0 0\"/>") +
      "</robot>";
  expectInputError(far, "joint 'j' origin", "lies beyond +-1000 m");
  expectInputError("<robot name=\"bad\">" + link("a") + link("b") +
                       joint("j", "a", "b", R"(lower="-1e300" upper="1" effort="5" velocity="2")") +
                       "</robot>",
                   "joint 'j' limit", "within +-10000");
}

TEST(RobotModelHardening, AMissingMovableJointNamesTheFileAndTheJoint) {
  const RobotModel model = RobotModel::loadFile(kAcrobot);
  try {
    model.qIndex("l_shoulder_pitch_joint");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::BadInput);
    EXPECT_EQ(e.file(), kAcrobot);
    EXPECT_EQ(e.field(), "joint 'l_shoulder_pitch_joint'");
  }
}

}  // namespace
}  // namespace mloco::robots
