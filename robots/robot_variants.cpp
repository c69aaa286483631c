#include "robots/robot_variants.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::embedded {
extern const char gorilla2_urdf[];
extern const std::size_t gorilla2_urdf_size;
}  // namespace mloco::embedded

namespace mloco::robots {
namespace {

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// Multiplies the numeric value of attribute `attr` inside every element matching `element`.
std::string scaleAttributes(const std::string& text, const std::string& element,
                            const std::vector<std::string>& attrs, double factor, const std::string& source) {
  const std::regex tag("<" + element + "\\b[^>]*>");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), tag);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    std::string t = it->str();
    for (const auto& a : attrs) {
      const std::regex attr("(\\b" + a + "\\s*=\\s*\")([^\"]*)(\")");
      std::smatch m;
      if (!std::regex_search(t, m, attr)) continue;
      double v = 0.0;
      try {
        std::size_t used = 0;
        v = std::stod(m[2].str(), &used);
      } catch (const std::exception&) {
        throw core::InputError(source, element + " " + a, "not a number: " + m[2].str());
      }
      t = m.prefix().str() + m[1].str() + formatNumber(v * factor) + m[3].str() + m.suffix().str();
    }
    out += text.substr(last, static_cast<std::size_t>(it->position()) - last) + t;
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  out += text.substr(last);
  return out;
}

}  // namespace

std::string scaleUrdfMass(const std::string& urdf, double factor, const std::string& source) {
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw core::InputError(source, "mass scale", "must be a positive number");
  std::string s = scaleAttributes(urdf, "mass", {"value"}, factor, source);
  return scaleAttributes(s, "inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}, factor, source);
}

RobotModel scaledDefaultRobot(double factor) {
  const std::string text(embedded::gorilla2_urdf, embedded::gorilla2_urdf_size);
  const std::string source = "<gorilla2 x " + formatNumber(factor) + " mass>";
  RobotModel model = RobotModel::parse(scaleUrdfMass(text, factor, source), source);
  attachDefaultSemantics(model);
  return model;
}

RobotModel scaledRobotFile(const std::string& path, double factor) {
  const std::string text = core::readInputFile(path, core::limits().text_bytes, "URDF", "--limit-text-mb");
  RobotModel model = RobotModel::parse(scaleUrdfMass(text, factor, path), path);
  attachSemanticsFile(model, semanticsPathFor(path));
  return model;
}

}  // namespace mloco::robots
