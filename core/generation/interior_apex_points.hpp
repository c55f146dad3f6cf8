// Points to try for a bad tet in the apex stage's second pass (apex_insertion.hpp). The
// first pass's points are the best apexes of boundary faces; a tet made only of interior faces
// gets none there, though its nodes may all be boundary nodes that no smoothing moves (S07
// with the refinement's stall stop: a tet of WCN 665 over a fan of needle triangles at a pole
// of the cavity sphere, three of its nodes on the sphere, none of its faces on it). Its
// candidates, in the order tried:
//  - the best apex (quality::best_apex_wcn) of each of its four faces, on either side of the
//    face, lowest bound first, only where that bound is below `below_wcn` (a flat tet's
//    faces have no clear inside: a point outside the domain finds no cavity);
//  - its circumcentre, when it lies within twice the longest edge of the tet's centroid;
//  - the midpoint of its longest edge.
// The caller judges each by inserting it (insert_by_cone) and keeping or rolling back.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

// Reusable buffers of insert_by_cone.
struct ConeScratch {
  std::vector<int32_t> cavity, cone, grow, slots;
  std::vector<uint8_t> in_cavity;
};

// Inserts `node` (isolated) by removing tet t and the tets around it that the node does not
// see and coning the cavity's boundary from the node: the cavity grows across each interior
// face whose plane has the node on its outer side, until every face of its boundary has the
// node strictly on its inner side (exact orientation), so every new tet is positive and
// covers what the cavity covered. Unlike Bowyer-Watson this takes t for any point that some
// cavity around t sees: a tet whose four nodes lie on a sphere of the surface (S07's poles:
// two faces of it on the surface) has that sphere for circumsphere, and no point of the
// domain is inside it. False, with the mesh unchanged, when a boundary face or a face to
// another region would have to be crossed, or past max_cavity_tets tets.
bool insert_by_cone(TetMesh& mesh, int32_t t, int32_t node, int max_cavity_tets,
                    ConeScratch& scratch);

// Clears `points` and fills it with at most max_points candidates for tet t (alive).
void interior_candidate_points(const TetMesh& mesh, int32_t t, double below_wcn, int max_points,
                               std::vector<std::array<double, 3>>& points);

}  // namespace tetmesh::generation
