// Error types. InputError maps to Python ValueError; SimulationError to gbmpp.SimulationError.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gbm {

/// A caller passed a value outside what is allowed. The message names field, value and range.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The run itself went wrong (non-finite state, unstable timestep). The state before it is kept.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Build a message from streamable parts: fail_input("radius[", i, "] = ", r, " ...").
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << parts);
  return os.str();
}

template <class... Parts>
[[noreturn]] void fail_input(const Parts&... parts) {
  throw InputError(concat(parts...));
}

/// Reject a value unless it is finite and > 0.
inline void require_positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    fail_input(field, " = ", value, " is not allowed: it must be finite and > 0");
}

/// Reject a value unless it is finite and >= 0.
inline void require_non_negative(const char* field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    fail_input(field, " = ", value, " is not allowed: it must be finite and >= 0");
}

inline void require_finite(const char* field, double value) {
  if (!std::isfinite(value)) fail_input(field, " = ", value, " is not allowed: it must be finite");
}

}  // namespace gbm
