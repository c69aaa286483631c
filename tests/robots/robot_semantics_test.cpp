#include "robots/robot_semantics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "robots/robot_model.hpp"

namespace mloco::robots {
namespace {

TEST(RobotSemantics, Gorilla2NamesItsLimbsEndEffectorsPosturesAndMarkers) {
  const RobotModel model = defaultRobot();
  const RobotSemantics& s = model.semantics();
  EXPECT_EQ(s.q(Side::Left, JointRole::Elbow), model.qIndex("l_elbow_joint"));
  EXPECT_EQ(s.q(Side::Right, JointRole::AnkleRoll), model.qIndex("r_ankle_roll_joint"));
  for (Side side : {Side::Left, Side::Right})
    for (EndEffectorKind kind : {EndEffectorKind::Sole, EndEffectorKind::Knuckle, EndEffectorKind::Hook})
      EXPECT_NE(s.find(kind, side), nullptr) << toString(kind);
  EXPECT_EQ(s.find(EndEffectorKind::Hook, Side::Left)->link, model.linkIndex("l_gripper"));
  const Eigen::VectorXd hang = s.apply("hang_right", Eigen::VectorXd::Zero(model.dof()));
  EXPECT_EQ(hang[model.qIndex("r_shoulder_pitch_joint")], -M_PI);
  EXPECT_EQ(hang.cwiseAbs().sum(), M_PI);
  EXPECT_EQ(s.markers().size(), 10u);
  EXPECT_EQ(s.marker("hand", Side::Left), 0);
  EXPECT_EQ(s.marker("neck"), 6);
  double fractions = 0.0;
  for (const auto& g : s.cogGroups()) fractions += g.fraction * g.segments.size();
  EXPECT_NEAR(fractions, 1.0, 1e-12);
}

TEST(RobotSemantics, ArmLengthIsDerivedFromTheModel) {
  const RobotModel model = defaultRobot();
  // Shoulder joints at z 0.37, grip point at -0.31 in base_link (robots/gorilla2/README.md).
  EXPECT_NEAR(model.semantics().armLength(model, Side::Left), 0.68, 1e-9);
  EXPECT_NEAR(model.semantics().armLength(model, Side::Right), 0.68, 1e-9);
}

core::InputError parseError(const std::string& yaml) {
  const RobotModel model = defaultRobot();
  try {
    RobotSemantics::parse(yaml, "bad.semantics.yaml", model);
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << yaml;
  return core::InputError("", "", "");
}

TEST(RobotSemantics, TheHookEnclosesBranchesUpToHalfItsOpening) {
  const RobotModel model = defaultRobot();
  // Palm face 2.0 cm behind the grip point, open finger 2.75 cm in front (README): 4.75 cm.
  EXPECT_NEAR(model.semantics().graspableRadius(model, Side::Left), 0.02375, 1e-9);
  EXPECT_NEAR(model.semantics().graspableRadius(model, Side::Right), 0.02375, 1e-9);
  EXPECT_EQ(RobotSemantics().graspableRadius(model, Side::Left), 0.0);
}

TEST(RobotSemantics, TheHookKnowsItsFingersFaceWhereverTheFingerIs) {
  const RobotModel model = defaultRobot();
  const RobotSemantics& sem = model.semantics();
  const world::HookGeometry hook = sem.hookGeometry(model, Side::Left);
  ASSERT_TRUE(hook.has_finger_face);
  const EndEffector* e = sem.find(EndEffectorKind::Hook, Side::Left);
  // The face's distance from the grip point along its normal, the finger at `closed` [rad].
  auto faceDistance = [&](double closed) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
    q[sem.q(Side::Left, JointRole::Gripper)] = closed;
    const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), q);
    const Eigen::Isometry3d X_GF = poses[e->link].inverse() * poses[e->finger_link];
    return (X_GF.rotation() * hook.finger_normal_F).dot(-(X_GF * hook.finger_face_F));
  };
  EXPECT_NEAR(faceDistance(0.0), hook.ahead, 1e-9);  // open: the wall at `ahead`
  // Closed (0.9 of its range, as ground_to_hang leaves it) the face cuts the grip point off.
  EXPECT_LT(faceDistance(1.08), 0.0);
}

TEST(RobotSemantics, BadFilesNameTheFieldAndTheReason) {
  struct Case {
    const char* yaml;
    const char* field;
    const char* reason;
  };
  const Case cases[] = {
      {"limbs: {left_arm: {side: left, joints: {elbow: no_such_joint}}}", "limbs.left_arm.joints.elbow",
       "no joint"},
      {"limbs: {left_arm: {side: up, joints: {}}}", "limbs.left_arm.side", "left or right"},
      {"limbs: {left_arm: {side: left, joints: {wrist: l_elbow_joint}}}", "limbs.left_arm.joints.wrist",
       "unknown joint role"},
      {"limbs: {left_arm: {side: left, joints: {elbow: head_fixed_joint}}}", "limbs.left_arm.joints.elbow",
       "fixed"},
      {"end_effectors: [{name: h, kind: claw, side: left, link: l_gripper}]", "end_effectors[0].kind",
       "hook"},
      {"end_effectors: [{name: h, kind: hook, side: left, link: nowhere}]", "end_effectors[0].link",
       "no link"},
      {"postures: {stand: {l_knee_joint: .nan}}", "postures.stand.l_knee_joint", "finite"},
      {"tracker: {markers: [{name: m, link: head}], cog: [{fraction: 1, segments: [[m, x]]}]}",
       "tracker.cog[0].segments[0][1]", "no tracker marker"},
      {"limbz: {}", "limbz", "did you mean 'limbs'"},
      {"motors: [{joints: [l_elbow_joint], reflected_inertia: -0.1}]", "motors[0].reflected_inertia",
       "[0, 100]"},
      {"motors: [{joints: [l_elbow_joint], reflected_inertia: .inf}]", "motors[0].reflected_inertia",
       "finite"},
      {"motors: [{joints: [no_such_joint], reflected_inertia: 0.1}]", "motors[0].joints[0]", "no joint"},
      {"motors: [{joints: [l_elbow_joint, l_elbow_joint], reflected_inertia: 0.1}]", "motors[0].joints[1]",
       "given twice"},
      {"motors: [{joints: [l_elbow_joint], inertia: 0.1}]", "motors[0].inertia", "unknown"},
  };
  for (const auto& c : cases) {
    const core::InputError e = parseError(c.yaml);
    EXPECT_EQ(e.file(), "bad.semantics.yaml");
    EXPECT_EQ(e.field(), c.field) << c.yaml;
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
  }
}

TEST(RobotSemantics, AModeNamesTheMissingRole) {
  const RobotModel model = defaultRobot();
  const RobotSemantics none;
  try {
    none.requireQ(Side::Left, JointRole::Elbow, "brachiation");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "limbs.left.elbow");
    EXPECT_NE(e.reason().find("brachiation"), std::string::npos);
  }
  EXPECT_THROW(model.semantics().apply("cartwheel", Eigen::VectorXd::Zero(model.dof())), core::InputError);
}

}  // namespace
}  // namespace mloco::robots
