// Nodal and cell field transfer (see field_transfer.hpp).
#include "transfer/field_transfer.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace tetmesh::transfer {
namespace {

bool same_point(const double* a, const double* b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// The tags of the boundary faces at each node, as CSR: tags of node v in
// tag[offset[v] .. offset[v + 1]), each once.
struct NodeTags {
  std::vector<int64_t> offset;
  std::vector<int32_t> tag;
};

NodeTags node_boundary_tags(const TetMesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> pairs;  // (node, tag)
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f)
      if (mesh.face_is_boundary(t, f))
        for (const int j : kLocalFaceNodes[f])
          pairs.emplace_back(mesh.tet(t)[j], mesh.face_tag(t, f));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  NodeTags out;
  out.offset.assign(static_cast<size_t>(mesh.node_count()) + 1, 0);
  out.tag.reserve(pairs.size());
  for (const auto& [v, tag] : pairs) {
    ++out.offset[static_cast<size_t>(v) + 1];
    out.tag.push_back(tag);
  }
  for (size_t v = 0; v < static_cast<size_t>(mesh.node_count()); ++v)
    out.offset[v + 1] += out.offset[v];
  return out;
}

// dst = sum of weight[j] * src[node j], or src of the node at p when one coincides with it.
template <int N>
void interpolate(const locate::MeshLocator& old, const int32_t* nodes, const double* weight,
                 const double* p, int ncomp, const double* src, double* dst) {
  for (int j = 0; j < N; ++j) {
    if (same_point(old.node(nodes[j]), p)) {
      std::memcpy(dst, src + static_cast<size_t>(ncomp) * nodes[j], sizeof(double) * ncomp);
      return;
    }
  }
  for (int c = 0; c < ncomp; ++c) dst[c] = 0;
  for (int j = 0; j < N; ++j) {
    const double* s = src + static_cast<size_t>(ncomp) * nodes[j];
    for (int c = 0; c < ncomp; ++c) dst[c] += weight[j] * s[c];
  }
}

}  // namespace

int64_t transfer_nodal(const locate::MeshLocator& old, const TetMesh& to, int ncomp,
                       const double* src, double* dst) {
  const NodeTags tags = node_boundary_tags(to);
  const int32_t n = to.node_count();
  int64_t outside = 0;
  std::vector<locate::Location> found(static_cast<size_t>(n));
  old.locate_many(found.size(), to.coordinates().data(), found.data());
  for (int32_t v = 0; v < n; ++v) {
    const double* p = to.node(v);
    double* out = dst + static_cast<size_t>(ncomp) * v;
    const locate::Location& loc = found[static_cast<size_t>(v)];
    outside += loc.distance > 0;
    // Beyond the old mesh, a boundary node goes to the nearest point of the old boundary
    // with one of its own tags (not to whichever hull face is nearest); inside, the tet
    // holding it is exact already.
    bool on_tagged = false;
    locate::SurfaceLocation best;
    if (loc.distance > 0)
      for (int64_t k = tags.offset[static_cast<size_t>(v)];
           k < tags.offset[static_cast<size_t>(v) + 1]; ++k) {
        const int32_t tag = tags.tag[static_cast<size_t>(k)];
        if (!old.has_tag(tag)) continue;
        const locate::SurfaceLocation s = old.nearest_on_tag(tag, p);
        if (!on_tagged || s.distance < best.distance) best = s;
        on_tagged = true;
      }
    if (on_tagged) {
      interpolate<3>(old, best.nodes.data(), best.bary.data(), p, ncomp, src, out);
    } else {
      interpolate<4>(old, old.tet(loc.tet), loc.bary.data(), p, ncomp, src, out);
    }
  }
  return outside;
}

void transfer_cell(const locate::MeshLocator& old, const TetMesh& to, int ncomp, const double* src,
                   double* dst) {
  std::vector<double> centroids;
  centroids.reserve(3 * static_cast<size_t>(to.live_tet_count()));
  for (int32_t t = 0; t < to.tet_slot_count(); ++t) {
    if (!to.tet_alive(t)) continue;
    for (int k = 0; k < 3; ++k) {
      double c = 0;
      for (int j = 0; j < 4; ++j) c += 0.25 * to.node(to.tet(t)[j])[k];
      centroids.push_back(c);
    }
  }
  std::vector<locate::Location> found(centroids.size() / 3);
  old.locate_many(found.size(), centroids.data(), found.data());
  for (size_t i = 0; i < found.size(); ++i)
    std::memcpy(dst + static_cast<size_t>(ncomp) * i,
                src + static_cast<size_t>(ncomp) * found[i].tet, sizeof(double) * ncomp);
}

}  // namespace tetmesh::transfer
