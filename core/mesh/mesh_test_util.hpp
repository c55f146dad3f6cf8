// Test support of the core/mesh tests: the status and the message of a call that throws.
#pragma once

#include <functional>
#include <string>

#include "common/status.hpp"

namespace tetmesh {

inline Status status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.status();
  }
  return Status::kOk;
}

inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace tetmesh
