// The sizing handle of the C API and its helpers, shared by the sizing constructors
// (tetmesh_capi_sizing.cpp) and the adaptation entry points (tetmesh_capi_adapt.cpp).
#pragma once

#include <memory>
#include <string>

#include "capi_internal.hpp"
#include "sizing/sizing_field.hpp"
#include "sizing/vdb_sizing.hpp"

// Immutable after construction: evaluate() only reads, so sharing across threads is safe.
struct tetmesh_sizing {
  std::shared_ptr<const tetmesh::sizing::SizingField> field;
  std::shared_ptr<const tetmesh::sizing::VdbSizing> grid;  // null for a field without a grid
  // A nodal sizing holds data only over the mesh it was built from (beyond it the grid just
  // grows toward hmax): tetmesh_adapt refuses a mesh that leaves this box.
  bool has_domain = false;
  double domain_lo[3] = {0, 0, 0}, domain_hi[3] = {0, 0, 0};
};

namespace tetmesh::capi {

// hmin, hmax and hgrad of an option set (NULL: defaults), checked.
inline sizing::SizingParams params_from(const tetmesh_options_t* options) {
  sizing::SizingParams p;
  if (!options) return p;
  require_live(options);
  p.hmin = options->options.hmin;
  p.hmax = options->options.hmax;
  p.hgrad = options->options.hgrad;
  p.threads = options->options.threads;
  if (p.hmax > 0 && p.hmin > p.hmax)
    invalid("params: hmin = " + std::to_string(p.hmin) +
            " is larger than hmax = " + std::to_string(p.hmax));
  sizing::validate(p);
  return p;
}

inline const tetmesh_sizing& require_sizing(const tetmesh_sizing_t* sizing) {
  require(sizing, "sizing");
  if (!is_live(Kind::kSizing, sizing))
    invalid(
        "sizing is not a live sizing handle (destroyed, or not made by a "
        "tetmesh_sizing_create_* function)");
  return *sizing;
}

inline tetmesh_sizing_t* publish_sizing(std::unique_ptr<tetmesh_sizing> s) {
  register_live(Kind::kSizing, s.get());
  return s.release();
}

}  // namespace tetmesh::capi
