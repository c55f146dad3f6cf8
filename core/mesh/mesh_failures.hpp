// Collects the failing elements of one validation step so that its message says how many
// fail and names the first few, instead of stopping at the first.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "common/format.hpp"

namespace tetmesh {

class FailureList {
 public:
  static constexpr size_t kShown = 3;

  // `element`: the first offending tet slot (or -1), `what`: a description of the failure.
  void add(int32_t element, std::string what) {
    if (count_ == 0) first_ = element;
    if (shown_.size() < kShown) shown_.push_back(std::move(what));
    ++count_;
  }
  bool empty() const { return count_ == 0; }
  int64_t count() const { return count_; }
  int32_t first() const { return first_; }

  // "<count> <one or many>: <first>; <second>; <third>; ...", e.g. "2 tets have zero volume:
  // tet 4 ...; tet 9 ..." (`one` for a count of 1, `many` otherwise).
  std::string message(const std::string& one, const std::string& many) const {
    std::string m = std::to_string(count_) + " " + (count_ == 1 ? one : many) + ": ";
    for (size_t i = 0; i < shown_.size(); ++i) m += (i ? "; " : "") + shown_[i];
    if (count_ > static_cast<int64_t>(shown_.size())) m += "; ...";
    return m;
  }

 private:
  int64_t count_ = 0;
  int32_t first_ = -1;
  std::vector<std::string> shown_;
};

}  // namespace tetmesh
