#include "planner/route.hpp"

#include <fstream>

#include "core/errors.hpp"
#include "world/recording.hpp"

namespace mloco::planner {

double Route::travelTime() const {
  double t = 0.0;
  for (const auto& s : segments) t += s.time;
  return t;
}

double Route::transitionTime() const {
  double t = 0.0;
  for (const auto& s : transitions) t += s.time;
  return t;
}

double Route::length() const {
  double l = 0.0;
  for (const auto& s : segments) l += s.length;
  return l;
}

double Route::lengthIn(const std::string& mode) const {
  double l = 0.0;
  for (const auto& s : segments)
    if (s.mode == mode) l += s.length;
  return l;
}

nlohmann::json routeToJson(const Route& route) {
  nlohmann::json j;
  j["total_time"] = route.totalTime();
  j["travel_time"] = route.travelTime();
  j["transition_time"] = route.transitionTime();
  j["length"] = route.length();
  j["segments"] = nlohmann::json::array();
  for (const auto& s : route.segments) {
    nlohmann::json w = nlohmann::json::array();
    for (const auto& p : s.waypoints) w.push_back({p.x(), p.y(), p.z()});
    j["segments"].push_back({{"mode", s.mode}, {"time", s.time}, {"length", s.length}, {"waypoints", w}});
  }
  j["transitions"] = nlohmann::json::array();
  for (const auto& t : route.transitions)
    j["transitions"].push_back(
        {{"where", {t.where.x(), t.where.y()}}, {"from", t.from}, {"to", t.to}, {"time", t.time}});
  return j;
}

void writeRouteJson(const Route& route, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw core::InputError(path, "", "cannot be opened for writing", core::ExitCode::MissingFile);
  out << routeToJson(route).dump(2) << "\n";
}

}  // namespace mloco::planner
