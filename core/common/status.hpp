// Status codes and the one exception type of the engine. The C API maps
// tetmesh::Error to its status codes; nothing else should be thrown on purpose.
#pragma once

#include <stdexcept>
#include <string>

namespace tetmesh {

// Values match tetmesh_status in capi/include/tetmesh.h.in (static_assert in capi).
enum class Status : int {
  kOk = 0,
  kStoppedEarly = 1,  // partial success: mesh valid, optimizer stopped before its goal
  kInvalidArgument = -1,
  kInvalidMesh = -2,
  kIoError = -3,
  kOutOfMemory = -4,
  kCancelled = -5,
  kUnsupported = -6,
  kInternal = -7,
  kBufferTooSmall = -8,  // a caller's capacity is below the needed size
};

class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

[[noreturn]] inline void fail(Status status, const std::string& message) {
  throw Error(status, message);
}

}  // namespace tetmesh
