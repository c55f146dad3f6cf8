// Field transfer between two meshes of one domain (old -> new, e.g. after adaptation or a
// remesh): nodal fields by linear interpolation in the old tets, cell fields by the old tet
// holding each new tet's centroid. Exact for fields linear in space (nodal) wherever the new
// nodes lie inside the old mesh or on its boundary.
//
// Arrays are node-major (value c of node i at src[ncomp * i + c]); tets are the live tets in
// slot order, as MeshLocator numbers them.
#pragma once

#include <cstdint>

#include "locate/mesh_locator.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::transfer {

// Nodal transfer. Each node of `to`:
//  - whose coordinates equal those of a node of the old tet (or triangle) found for it takes
//    that node's values (so fixed nodes that did not move copy theirs exactly);
//  - inside the old mesh: interpolated in the old tet holding it (for a node on the old
//    boundary that is the interpolation on the old boundary triangle);
//  - outside it (counted): a boundary node of `to` takes the values at the nearest point of
//    the old boundary triangles with one of its tags (the tags of its boundary faces that the
//    old mesh has), any other node those at the nearest point of the old hull.
// `old` must be a locator of `from` built with tagged surfaces. Returns the number of nodes
// of `to` that lie outside the old mesh.
int64_t transfer_nodal(const locate::MeshLocator& old, const TetMesh& to, int ncomp,
                       const double* src, double* dst);

// Cell transfer: the value of the old tet holding the centroid of each live tet of `to` (the
// nearest hull tet for a centroid outside).
void transfer_cell(const locate::MeshLocator& old, const TetMesh& to, int ncomp, const double* src,
                   double* dst);

}  // namespace tetmesh::transfer
