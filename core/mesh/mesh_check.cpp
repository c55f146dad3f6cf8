// TetMesh::check: the full validity test of a mesh (after building, after every optimize,
// and in the tests), counting every failing element.
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/mesh_faces.hpp"
#include "mesh/mesh_failures.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

namespace {

// The first problem of live tet t, or "" (node ids, volume, links, tags, embedding).
std::string tet_problem(const TetMesh& m, int32_t t, bool require_positive, int base) {
  // Names are built only for a failure: this runs on every tet after every optimize.
  auto tet_name = [&] { return "tet " + std::to_string(t + base); };
  const int32_t* n = m.tet(t);
  for (int i = 0; i < 4; ++i) {
    if (n[i] < 0 || n[i] >= m.node_count()) return tet_name() + " has an out-of-range node";
    for (int j = 0; j < i; ++j)
      if (n[i] == n[j]) return tet_name() + " repeats node " + std::to_string(n[i] + base);
  }
  if (require_positive && orientation(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3])) <= 0)
    return tet_name() + " has non-positive volume " + format_g(m.tet_volume(t));
  for (int f = 0; f < 4; ++f) {
    const int32_t code = 4 * t + f, nb = m.neighbor(t, f);
    auto face = [&] { return tet_name() + " face " + std::to_string(f); };
    if (nb < 0) {
      if (!m.face_is_boundary(t, f))
        return tet_name() + " has an untagged hull face " + face_string(face_key(n, f), base);
      continue;
    }
    const int32_t u = nb >> 2;
    if (u < 0 || u >= m.tet_slot_count() || !m.tet_alive(u))
      return tet_name() + " points to a dead neighbor";
    if (m.neighbor(u, nb & 3) != code) return face() + ": adjacency is not symmetric";
    if (face_key(m.tet(u), nb & 3) != face_key(n, f))
      return face() + ": neighbor does not share the face";
    if (m.face_tag(u, nb & 3) != m.face_tag(t, f)) return face() + ": tags differ on the two sides";
    if (m.region(u) != m.region(t) && !m.face_is_boundary(t, f))
      return face() + ": region interface without a boundary tag";
    if (same_nodes(n, m.tet(u)))
      return tet_name() + " and tet " + std::to_string(u + base) + " have the same four nodes";
    if (!faces_wound_oppositely(n, f, m.tet(u), nb & 3))
      return tet_name() + " and tet " + std::to_string(u + base) +
             " lie on the same side of their shared face " + face_string(face_key(n, f), base) +
             " (folded)";
  }
  return "";
}

}  // namespace

MeshCheck TetMesh::check(bool require_positive, int base, int threads) const {
  auto bad = [](int32_t t, const std::string& msg) { return MeshCheck{false, t, 1, msg}; };
  const int32_t slots = tet_slot_count();
  if (tet_nodes_.size() != 4 * static_cast<size_t>(slots) ||
      tet_neighbors_.size() != tet_nodes_.size() || face_tags_.size() != tet_nodes_.size())
    return bad(-1, "array sizes disagree");
  int32_t dead = 0;
  for (int32_t t = 0; t < slots; ++t) dead += !tet_alive(t);
  if (dead != static_cast<int32_t>(free_slots_.size()))
    return bad(-1, "free list does not match dead slots");
  for (int32_t t : free_slots_)
    if (t < 0 || t >= slots || tet_alive(t))
      return bad(t, "free list holds a live or invalid slot");

  FailureList failing;
  bool ids_in_range = true;
  auto check_tets = [&](int32_t begin, int32_t end, FailureList& out, bool& ids_ok) {
    for (int32_t t = begin; t < end; ++t) {
      if (!tet_alive(t)) continue;
      for (int i = 0; i < 4; ++i) ids_ok &= tet(t)[i] >= 0 && tet(t)[i] < node_count();
      const std::string problem = tet_problem(*this, t, require_positive, base);
      if (!problem.empty()) out.add(t, problem);
    }
  };
  // The per-tet tests were a tenth of an optimize call's serial tail at 1M tets. A second
  // thread only where it pays for its start; it only tells whether its half holds a problem,
  // which the calling thread then lists itself, in slot order.
  constexpr int32_t kMinSlotsForTwoThreads = 20000;
  const int32_t half = slots / 2;
  bool second_ok = true, second_ids_ok = true;
  std::thread helper;
  if (threads >= 2 && slots >= kMinSlotsForTwoThreads) {
    try {
      helper = std::thread([&] {
        try {
          FailureList second;
          check_tets(half, slots, second, second_ids_ok);
          second_ok = second.empty();
        } catch (...) {
          second_ok = false;  // listed again below, where an error can reach the caller
        }
      });
    } catch (const std::system_error&) {
      // No thread to be had: the serial check below.
    }
  }
  if (helper.joinable()) {
    try {
      check_tets(0, half, failing, ids_in_range);
    } catch (...) {
      helper.join();
      throw;
    }
    helper.join();
    ids_in_range &= second_ids_ok;
    if (!second_ok) check_tets(half, slots, failing, ids_in_range);
  } else {
    check_tets(0, slots, failing, ids_in_range);
  }
  // Faces in three tets, and shared faces whose tets are not linked (face keys index by node,
  // so only when every node id is in range).
  if (ids_in_range)
    for_each_face(*this, [&](const FaceKey& key, const int32_t* codes, int count) {
      if (count > 2)
        failing.add(codes[0] >> 2, "face " + face_string(key, base) + " is shared by " +
                                       std::to_string(count) + " tets");
      else if (count == 2 && tet_neighbors_[codes[0]] != codes[1])
        failing.add(codes[0] >> 2, "face " + face_string(key, base) +
                                       " is shared by two tets that are not linked");
    });
  for (int32_t v = 0; v < node_count(); ++v) {
    const int32_t t = node_tet_[v];
    if (t < 0) continue;
    if (t >= slots || !tet_alive(t) || local_index(tet(t), v) < 0)
      failing.add(t, "node " + std::to_string(v + base) + ": node_tet is not an incident live tet");
  }
  if (failing.empty()) return {};
  return MeshCheck{false, failing.first(), failing.count(), failing.message("problem", "problems")};
}

}  // namespace tetmesh
