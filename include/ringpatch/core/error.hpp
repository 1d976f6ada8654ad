// ringpatch/core/error.hpp — the one exception type of ringpatch and the exit codes of the
// command line (docs/command_line.md). Every error a user can cause is an Error with a code and a
// one-line message that names the file, line and key involved.
#pragma once

#include <stdexcept>
#include <string>

namespace ringpatch {

enum class ExitCode : int {
  ok = 0,
  usage = 64,     // bad command line
  no_input = 66,  // an input file is missing or unreadable
  internal = 70,  // a bug: an invariant broke
  io = 74,        // an output could not be written
  stopped = 75,   // stopped by signal / STOP file / wall-clock limit after a checkpoint
  config = 78,    // bad configuration
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

inline Error config_error(const std::string& m) {
  return {ExitCode::config, m};
}
inline Error input_error(const std::string& m) {
  return {ExitCode::no_input, m};
}
inline Error io_error(const std::string& m) {
  return {ExitCode::io, m};
}
inline Error internal_error(const std::string& m) {
  return {ExitCode::internal, m};
}
inline Error usage_error(const std::string& m) {
  return {ExitCode::usage, m};
}

}  // namespace ringpatch
