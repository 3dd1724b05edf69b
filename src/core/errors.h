// Errors that reach the user: one exception type carrying the exit code of the
// documented contract (2 bad usage or input, 1 runtime failure). Library stages throw;
// only the app boundary catches and prints.
#pragma once

#include <stdexcept>
#include <string>

namespace handar {

enum class ExitCode : int { kOk = 0, kRuntimeFailure = 1, kBadInput = 2 };

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// Bad usage or bad input: a file, a value or an argument the user can fix.
inline Error InputError(const std::string& message) { return Error(ExitCode::kBadInput, message); }

// The input was fine but something failed while running.
inline Error RuntimeFailure(const std::string& message) {
  return Error(ExitCode::kRuntimeFailure, message);
}

}  // namespace handar
