#include "locomotion/brachiation/brachiation_params.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"

namespace mloco::locomotion::brachiation {
namespace {

TEST(BrachiationParams, TheEmbeddedDefaultsDescribeBothStyles) {
  const BrachiationParams& p = BrachiationParams::defaults();
  EXPECT_EQ(p.swing.period, 2.0);
  EXPECT_EQ(p.overhand.duration, 1.2);
  EXPECT_EQ(p.sidehand.duration, 1.4);
  EXPECT_EQ(p.longestWindow(), 1.4);
  ASSERT_EQ(p.overhand.behaviours.size(), 4u);
  EXPECT_EQ(p.overhand.behaviours[3].name, "arm_reaching");
  EXPECT_FALSE(p.sidehand.behaviours[3].primitives[0].value.back().has_value());  // back to "from"
  ASSERT_EQ(p.coefficients.size(), 6u);
  EXPECT_EQ(p.coefficients[5].kind, core::CoefficientRef::Kind::RelativeTiming);
  // The CLI's learner is the library's default.
  EXPECT_EQ(p.learning.model, core::GradientModel::Affine);
  EXPECT_TRUE(p.learning.broyden);
  EXPECT_EQ(p.learning.max_steps, 14);
  // Over-hand reaches into the hook by inverse kinematics; side-hand does without.
  EXPECT_TRUE(p.overhand.reach_servo.enabled);
  EXPECT_FALSE(p.sidehand.reach_servo.enabled);
  EXPECT_LE(p.overhand.reach_servo.max_rate, 1.0);
}

TEST(BrachiationParams, AFileOverridesOnlyTheKeysItGives) {
  const BrachiationParams p = BrachiationParams::parse(
      "swing: {period: 1.8}\nlearning: {model: paper, broyden: false}\n"
      "overhand: {duration: 1.1}\n",
      "mine.yaml");
  EXPECT_EQ(p.swing.period, 1.8);
  EXPECT_EQ(p.swing.hip_amplitude, BrachiationParams::defaults().swing.hip_amplitude);
  EXPECT_EQ(p.learning.model, core::GradientModel::Paper);
  EXPECT_EQ(p.overhand.duration, 1.1);
  // The learner's return_to_best / trust_damping are off in the embedded file, on when a file says so.
  EXPECT_FALSE(BrachiationParams::defaults().learning.return_to_best);
  EXPECT_FALSE(BrachiationParams::defaults().learning.trust_damping);
  const BrachiationParams q =
      BrachiationParams::parse("learning: {return_to_best: true, trust_damping: true}\n", "mine.yaml");
  EXPECT_TRUE(q.learning.return_to_best);
  EXPECT_TRUE(q.learning.trust_damping);
  EXPECT_EQ(q.learning.broyden, BrachiationParams::defaults().learning.broyden);
  EXPECT_EQ(p.overhand.behaviours.size(), 4u);  // the primitives are kept
}

TEST(BrachiationParams, BadValuesNameTheFileAndTheField) {
  struct Case {
    const char* yaml;
    const char* field;
  };
  const Case cases[] = {
      {"swing: {period: -1}", "swing.period"},
      {"swing: {perod: 2}", "swing.perod"},
      {"grasp: {catch_force: .nan}", "grasp.catch_force"},
      {"learning: {method: sgd}", "learning.method"},
      {"learning: {return_to_best: maybe}", "learning.return_to_best"},
      {"learning: {max_steps: 0}", "learning.max_steps"},
      {"learning: {lower: 3, upper: 2}", "learning"},
      {"overhand: {behaviours: [{name: b, primitives: [{side: up, joint: elbow, at: [0, 1], value: [0, "
       "1]}]}]}",
       "overhand.behaviours[0].primitives[0].side"},
      {"overhand: {behaviours: [{name: b, primitives: [{side: free, joint: wrist, at: [0, 1], value: [0, "
       "1]}]}]}",
       "overhand.behaviours[0].primitives[0].joint"},
      {"overhand: {behaviours: [{name: b, primitives: [{side: free, joint: elbow, at: [0, 0.5], value: [0, "
       "1]}]}]}",
       "overhand.behaviours[0].primitives[0].at"},
      {"overhand: {behaviours: [{name: b, primitives: [{side: free, joint: elbow, at: [0, 1], value: "
       "[0]}]}]}",
       "overhand.behaviours[0].primitives[0]"},
      {"coefficients: [{name: a, behaviour: b, kind: activation}]", "coefficients"},
      {"performance_scales: [1, 2]", "performance_scales"},
      {"overhand: {reach_servo: {max_rate: 1.5}}", "overhand.reach_servo.max_rate"},
      {"overhand: {reach_servo: {start: 1.2}}", "overhand.reach_servo.start"},
      {"sidehand: {reach_servo: {gian: 3}}", "sidehand.reach_servo.gian"},
      {"sidehand: {continue_at_catch: -0.1}", "sidehand.continue_at_catch"},
  };
  for (const auto& c : cases) {
    try {
      BrachiationParams::parse(c.yaml, "mine.yaml");
      ADD_FAILURE() << "no error for " << c.yaml;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.file(), "mine.yaml");
      EXPECT_EQ(e.field(), c.field) << c.yaml << ": " << e.what();
      EXPECT_EQ(e.code(), core::ExitCode::BadInput);
    }
  }
  EXPECT_THROW(BrachiationParams::loadFile("/no/such/params.yaml"), core::InputError);
}

}  // namespace
}  // namespace mloco::locomotion::brachiation
