#pragma once
// Errors that reach the user: each carries the exit code the `mloco` command returns for it, and
// input errors name the file, the field and the reason.
#include <stdexcept>
#include <string>

namespace mloco::core {

/// Process exit codes of the `mloco` command; each failure class has its own.
enum class ExitCode : int {
  Ok = 0,
  Failure = 1,      ///< the run completed but its goal was not met (robot fell, not learned, ...)
  Usage = 2,        ///< bad command-line arguments
  MissingFile = 3,  ///< an input file does not exist or cannot be read
  BadInput = 4,     ///< an input file is malformed or holds an invalid value
  Diverged = 5,     ///< the simulation produced a non-finite or exploding state
  Unreachable = 6,  ///< the planner proved the goal unreachable
  Internal = 70,    ///< a bug: an invariant of mloco itself broke
};

/// Base of all mloco errors that the CLI reports as a message plus exit code.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// An input file is missing or holds something invalid. what() reads "FILE: FIELD: REASON".
class InputError : public Error {
 public:
  InputError(std::string file, std::string field, std::string reason, ExitCode code = ExitCode::BadInput)
      : Error(code, compose(file, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string compose(const std::string& file, const std::string& field, const std::string& reason) {
    std::string out = file.empty() ? std::string("<input>") : file;
    if (!field.empty()) out += ": " + field;
    return out + ": " + reason;
  }

  std::string file_;
  std::string field_;
  std::string reason_;
};

/// Throws InputError(file, "", "cannot read file", MissingFile) unless `path` is a readable file.
void requireReadableFile(const std::string& path);

}  // namespace mloco::core
