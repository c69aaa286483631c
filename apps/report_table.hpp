#pragma once
// The two-column result table the episode commands print on stdout (name, value).
#include <cstdio>
#include <string>

namespace mloco::apps {

/// One row: the name left-aligned in 22 columns, then the value.
inline void tableRow(const char* name, const std::string& value) {
  std::printf("%-22s %s\n", name, value.c_str());
}

/// A number with three decimals and its unit (e.g. " m/s").
inline std::string fixed3(double value, const char* unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f%s", value, unit);
  return std::string(text);
}

}  // namespace mloco::apps
