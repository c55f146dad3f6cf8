// The TetGen 1.5 adapter: the only translation unit of tetmesh that includes <tetgen.h>
// (AGPL-3+; built only with TETMESH_WITH_TETGEN, which defines TETMESH_HAVE_TETGEN=1).
// TetGen is an alternative initial mesher and the baseline of the benchmarks.
//
// The call validates the surface first with surface::check_surface (TetGen asserts or
// crashes on bad input: flat, open, degenerate, huge or self-intersecting surfaces), is
// serialized with a mutex (TetGen keeps global state), may be called from any thread, and
// turns every TetGen failure into a tetmesh::Error (TetGen 1.5.0 cannot unwind its own
// failures safely; the .cpp explains how it is contained). Output arrays are 0-based, tets
// positively oriented (orient3d > 0), tris the boundary triangles (hull faces and faces
// between regions) with their tags, tet_refs the region attribute ("A") or 0, fixed_nodes
// empty.
//
// Switches are TetGen's command-line letters without the dash. "Q" (quiet) and "z" (0-based)
// are always added. Letters that would write files, print, or change the shape of the output
// (g k v V C h f o2 N E F B d w m i R x ...) are rejected with Status::kInvalidArgument.
// Known limits of a *failed* TetGen run: TetGen may print a diagnostic line on stdout, and it
// leaks some KB of its own buffers.
#pragma once

#include <string>

#include "io/mesh_io.hpp"

namespace tetmesh::generation {

// Tetrahedralizes the interior of a closed triangle surface (a PLC, "p" is implied), e.g.
// switches "pq1.414Y" (quality, surface kept) or "pYa0.01O0". Every triangle is its own
// facet, its tag the facet marker (0 when tri_tags is empty), so output tris carry the input
// tags. With "Y" no Steiner point is put on the surface; then, if every input vertex is used
// by a triangle and no two coincide, node i of the output is input vertex i (bit-identical)
// and the Steiner points follow. Boundary triangles are oriented out of the mesh (a face
// between two regions: out of the region with the smaller ref).
// Throws Error(kInvalidMesh) for a surface that check_surface refuses (multi-region form:
// edges of more than two triangles are interfaces, accepted), naming the triangles;
// Error(kInvalidArgument) for bad switches and when TetGen rejects the surface anyway
// (features below tolerance, facets too close); Error(kOutOfMemory) and Error(kInternal)
// for TetGen's other failures.
io::MeshData tetgen_tetrahedralize(const io::SurfaceData& surface, const std::string& switches);

}  // namespace tetmesh::generation
