#include "locomotion/brachiation/brachiation_params.hpp"

#include <algorithm>

#include "core/yaml_node.hpp"
#include "embedded_brachiation_params.hpp"

namespace mloco::locomotion::brachiation {
namespace {

constexpr int kCoefficients = 6;  // r3, r4, r5, r6, t3, t4 (the paper's eq. 13)

robots::JointRole readRole(const core::YamlNode& n) {
  const std::string s = n.asString();
  for (int r = 0; r < robots::kJointRoleCount; ++r)
    if (s == robots::roleName(static_cast<robots::JointRole>(r))) return static_cast<robots::JointRole>(r);
  n.fail("unknown joint role '" + s + "'");
}

PrimitiveSpec readPrimitive(const core::YamlNode& n) {
  n.allowKeys({"side", "joint", "at", "value", "mirror"});
  PrimitiveSpec p;
  const std::string side = n.at("side").asString();
  if (side == "support")
    p.limb = Limb::Support;
  else if (side == "free")
    p.limb = Limb::Free;
  else if (side == "both")
    p.limb = Limb::Both;
  else
    n.at("side").fail("expected support, free or both, got '" + side + "'");
  p.joint = readRole(n.at("joint"));
  for (const auto& a : n.at("at").items()) p.at.push_back(a.asNumber());
  for (const auto& v : n.at("value").items())
    p.value.push_back(v.isScalar() && v.asString() == "from" ? std::nullopt
                                                             : std::optional<double>(v.asNumber()));
  if (p.at.size() < 2 || p.at.size() != p.value.size())
    n.fail("'at' and 'value' need the same number of knots, at least 2");
  if (p.at.front() != 0.0 || p.at.back() != 1.0 || !std::is_sorted(p.at.begin(), p.at.end()) ||
      std::adjacent_find(p.at.begin(), p.at.end()) != p.at.end())
    n.at("at").fail("knot fractions must rise strictly from 0 to 1");
  const std::string mirror = n.string("mirror", "none");
  if (mirror == "support")
    p.mirror = Mirror::Support;
  else if (mirror == "free")
    p.mirror = Mirror::Free;
  else if (mirror != "none")
    n.at("mirror").fail("expected support, free or none, got '" + mirror + "'");
  return p;
}

void readServo(const core::YamlNode& n, ReachServo& s) {
  n.allowKeys({"enabled", "start", "gain", "max_rate", "clearance", "engage", "max_offset", "damping"});
  s.enabled = n.flag("enabled", s.enabled);
  s.start = n.nonNegative("start", s.start);
  if (s.start > 1.0) n.at("start").fail("must be a window fraction, 0 ... 1");
  s.gain = n.positive("gain", s.gain);
  s.max_rate = n.positive("max_rate", s.max_rate);
  if (s.max_rate > 1.0) n.at("max_rate").fail("must not exceed the velocity limit (1)");
  s.clearance = n.nonNegative("clearance", s.clearance);
  s.engage = n.positive("engage", s.engage);
  s.max_offset = n.positive("max_offset", s.max_offset);
  s.damping = n.positive("damping", s.damping);
}

void readDesign(const core::YamlNode& n, LocomotionDesign& d) {
  n.allowKeys({"duration", "behaviours", "reach_servo", "free_hook_clearance", "continue_at_catch"});
  d.duration = n.positive("duration", d.duration);
  d.free_hook_clearance = n.number("free_hook_clearance", d.free_hook_clearance);
  d.continue_at_catch = n.nonNegative("continue_at_catch", d.continue_at_catch);
  if (auto r = n.find("reach_servo")) readServo(*r, d.reach_servo);
  if (auto list = n.find("behaviours")) {
    d.behaviours.clear();
    for (const auto& b : list->items()) {
      b.allowKeys({"name", "primitives"});
      BehaviourSpec spec;
      spec.name = b.at("name").asString();
      for (const auto& p : b.at("primitives").items()) spec.primitives.push_back(readPrimitive(p));
      d.behaviours.push_back(std::move(spec));
    }
  }
}

void readSwing(const core::YamlNode& n, SwingParams& s) {
  n.allowKeys({"period", "hip_amplitude", "hip_phase", "hip_lift", "knee_amplitude", "knots",
               "required_amplitude", "secondary_required", "max_cycles", "extreme_spacing",
               "extreme_threshold", "arm_return_time", "arm_return", "approach_rate", "clearance_margin",
               "clearance_swing", "tucked_hip_center", "tucked_hip_amplitude"});
  s.period = n.positive("period", s.period);
  s.hip_amplitude = n.number("hip_amplitude", s.hip_amplitude);
  s.hip_phase = n.number("hip_phase", s.hip_phase);
  s.hip_lift = n.number("hip_lift", s.hip_lift);
  s.knee_amplitude = n.number("knee_amplitude", s.knee_amplitude);
  s.clearance_margin = n.nonNegative("clearance_margin", s.clearance_margin);
  s.clearance_swing = n.nonNegative("clearance_swing", s.clearance_swing);
  if (s.clearance_swing > 1.5) n.at("clearance_swing").fail("must be at most 1.5 rad");
  s.tucked_hip_center = n.number("tucked_hip_center", s.tucked_hip_center);
  s.tucked_hip_amplitude = n.nonNegative("tucked_hip_amplitude", s.tucked_hip_amplitude);
  s.approach_rate = n.positive("approach_rate", s.approach_rate);
  if (s.approach_rate > 1.0)
    n.at("approach_rate").fail("must be at most 1 (a fraction of the velocity limit)");
  s.knots = static_cast<int>(n.integer("knots", s.knots));
  if (s.knots < 4 || s.knots > 200) n.at("knots").fail("must be 4 ... 200");
  s.required_amplitude = n.positive("required_amplitude", s.required_amplitude);
  s.secondary_required = n.positive("secondary_required", s.secondary_required);
  s.max_cycles = static_cast<int>(n.integer("max_cycles", s.max_cycles));
  if (s.max_cycles < 1 || s.max_cycles > 1000) n.at("max_cycles").fail("must be 1 ... 1000");
  s.extreme_spacing = n.positive("extreme_spacing", s.extreme_spacing);
  s.extreme_threshold = n.nonNegative("extreme_threshold", s.extreme_threshold);
  s.arm_return_time = n.positive("arm_return_time", s.arm_return_time);
  if (auto r = n.find("arm_return")) {
    r->allowKeys({"shoulder_pitch", "shoulder_roll", "elbow"});
    s.return_shoulder_pitch = r->number("shoulder_pitch", s.return_shoulder_pitch);
    s.return_shoulder_roll = r->number("shoulder_roll", s.return_shoulder_roll);
    s.return_elbow = r->number("elbow", s.return_elbow);
  }
}

void readGrasp(const core::YamlNode& n, GraspParams& g) {
  n.allowKeys({"catch_force", "confirm_time", "confirm_timeout", "arm_clearance", "give_up_after",
               "finger_preload", "finger_open_rate", "open_free_finger"});
  g.catch_force = n.positive("catch_force", g.catch_force);
  g.confirm_time = n.nonNegative("confirm_time", g.confirm_time);
  g.confirm_timeout = n.positive("confirm_timeout", g.confirm_timeout);
  g.arm_clearance = n.nonNegative("arm_clearance", g.arm_clearance);
  g.give_up_after = n.nonNegative("give_up_after", g.give_up_after);
  g.finger_preload = n.nonNegative("finger_preload", g.finger_preload);
  if (g.finger_preload > 1.0) n.fail("finger_preload is a share of the finger's effort limit, at most 1");
  g.finger_open_rate = n.positive("finger_open_rate", g.finger_open_rate);
  if (g.finger_open_rate > 1.0)
    n.fail("finger_open_rate is a share of the finger's velocity limit, at most 1");
  g.open_free_finger = n.flag("open_free_finger", g.open_free_finger);
}

void readCoefficients(const core::YamlNode& n, std::vector<CoefficientSpec>& out) {
  const auto items = n.items();
  if (items.size() != kCoefficients) n.fail("exactly six coefficients (r3, r4, r5, r6, t3, t4) are learned");
  out.clear();
  for (const auto& c : items) {
    c.allowKeys({"name", "behaviour", "kind"});
    CoefficientSpec spec;
    spec.name = c.at("name").asString();
    spec.behaviour = c.at("behaviour").asString();
    const std::string kind = c.at("kind").asString();
    if (kind == "activation")
      spec.kind = core::CoefficientRef::Kind::Activation;
    else if (kind == "timing")
      spec.kind = core::CoefficientRef::Kind::RelativeTiming;
    else
      c.at("kind").fail("expected activation or timing, got '" + kind + "'");
    out.push_back(spec);
  }
}

void readLearning(const core::YamlNode& n, LearningOptions& l) {
  n.allowKeys({"method", "model", "exploration", "step_from_best", "trust_damping", "return_to_best",
               "broyden", "backtrack", "max_steps", "max_step", "alpha", "max_trials", "lower", "upper",
               "tolerance"});
  if (auto m = n.find("method")) {
    const std::string s = m->asString();
    if (s == "newton")
      l.method = LearningMethod::Newton;
    else if (s == "fd")
      l.method = LearningMethod::FiniteDifference;
    else if (s == "es")
      l.method = LearningMethod::Evolution;
    else
      m->fail("expected newton, fd or es, got '" + s + "'");
  }
  if (auto m = n.find("model")) {
    const std::string s = m->asString();
    if (s == "affine")
      l.model = core::GradientModel::Affine;
    else if (s == "paper")
      l.model = core::GradientModel::Paper;
    else
      m->fail("expected affine or paper, got '" + s + "'");
  }
  if (auto m = n.find("exploration")) {
    const std::string s = m->asString();
    if (s == "coordinate")
      l.exploration = core::Exploration::Coordinate;
    else if (s == "rotated")
      l.exploration = core::Exploration::Rotated;
    else
      m->fail("expected coordinate or rotated, got '" + s + "'");
  }
  // The paper's learner explores one coefficient at a time unless told otherwise (then refused).
  if (n.find("model") && !n.find("exploration") && l.model == core::GradientModel::Paper)
    l.exploration = core::Exploration::Coordinate;
  if (l.exploration == core::Exploration::Rotated && l.model == core::GradientModel::Paper)
    n.fail(
        "exploration 'rotated' needs model 'affine' (the paper's model explores one coefficient at a time)");
  l.step_from_best = n.flag("step_from_best", l.step_from_best);
  l.trust_damping = n.flag("trust_damping", l.trust_damping);
  l.return_to_best = n.flag("return_to_best", l.return_to_best);
  l.broyden = n.flag("broyden", l.broyden);
  l.backtrack = n.flag("backtrack", l.backtrack);
  l.max_steps = static_cast<int>(n.integer("max_steps", l.max_steps));
  if (l.max_steps < 1 || l.max_steps > 50) n.at("max_steps").fail("must be 1 ... 50");
  l.max_step = n.positive("max_step", l.max_step);
  l.alpha = n.positive("alpha", l.alpha);
  l.max_trials = static_cast<int>(n.integer("max_trials", l.max_trials));
  if (l.max_trials < 1 || l.max_trials > 10000) n.at("max_trials").fail("must be 1 ... 10000");
  l.lower = n.positive("lower", l.lower);
  l.upper = n.positive("upper", l.upper);
  if (!(l.lower < l.upper)) n.fail("lower must be below upper");
  l.tolerance = n.positive("tolerance", l.tolerance);
}

BrachiationParams read(const core::YamlNode& root, BrachiationParams p) {
  root.allowKeys(
      {"swing", "grasp", "overhand", "sidehand", "coefficients", "trial", "performance_scales", "learning"});
  if (auto n = root.find("swing")) readSwing(*n, p.swing);
  if (auto n = root.find("grasp")) readGrasp(*n, p.grasp);
  if (auto n = root.find("overhand")) readDesign(*n, p.overhand);
  if (auto n = root.find("sidehand")) readDesign(*n, p.sidehand);
  if (auto n = root.find("coefficients")) readCoefficients(*n, p.coefficients);
  if (auto n = root.find("trial")) {
    n->allowKeys({"settle"});
    p.settle = n->nonNegative("settle", p.settle);
  }
  if (auto n = root.find("performance_scales")) {
    p.performance_scales.clear();
    for (const auto& s : n->items()) p.performance_scales.push_back(s.asPositive());
    if (p.performance_scales.size() != kCoefficients) n->fail("six error scales are needed");
  }
  if (auto n = root.find("learning")) readLearning(*n, p.learning);
  return p;
}

}  // namespace

const char* toString(Style style) {
  return style == Style::Overhand ? "overhand" : "sidehand";
}

double BrachiationParams::longestWindow() const {
  return std::max(overhand.duration, sidehand.duration);
}

const BrachiationParams& BrachiationParams::defaults() {
  static const BrachiationParams params =
      read(core::YamlNode::parse(std::string(embedded::brachiation_params, embedded::brachiation_params_size),
                                 "<brachiation_params.yaml>"),
           BrachiationParams{});
  return params;
}

BrachiationParams BrachiationParams::loadFile(const std::string& path, BrachiationParams base) {
  return read(core::YamlNode::loadFile(path), std::move(base));
}

BrachiationParams BrachiationParams::parse(const std::string& yaml, const std::string& source,
                                           BrachiationParams base) {
  return read(core::YamlNode::parse(yaml, source), std::move(base));
}

}  // namespace mloco::locomotion::brachiation
