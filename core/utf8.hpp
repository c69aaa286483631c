#pragma once
// UTF-8 validation for names read from files (recordings, URDF, worlds): pictures, HTML and JSON need
// valid text, and a name that is not is refused where it is read, naming the field.
#include <cstddef>
#include <string>

namespace mloco::core {

/// Offset of the first byte that does not belong to a well-formed UTF-8 sequence (overlong forms,
/// surrogates and code points above U+10FFFF are ill-formed), or std::string::npos if `text` is valid.
std::size_t invalidUtf8Offset(const std::string& text);

inline bool isValidUtf8(const std::string& text) {
  return invalidUtf8Offset(text) == std::string::npos;
}

}  // namespace mloco::core
