#include "generation/generate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "common/status.hpp"
#include "generation/domain_parts.hpp"
#include "generation/simply_partitioned.hpp"
#include "io/mesh_io.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/statistics.hpp"
#include "quality/surface_bound.hpp"
#include "sizing/sizing_field.hpp"
#include "surface/surface_check.hpp"
#include "surface/surface_tags.hpp"

namespace tetmesh::generation {
namespace {

const std::string kData = TETMESH_TEST_DATA_DIR "/surfaces/";

// The volume the mesh must fill: the largest shell minus the shells inside it (holes and
// Cart3D bodies alike), all taken by absolute value.
double domain_volume(const io::SurfaceData& s) {
  const surface::SurfaceInfo info = surface::check_surface(s);
  std::vector<double> v;
  for (double x : info.shell_volume) v.push_back(std::fabs(x));
  std::sort(v.rbegin(), v.rend());
  double volume = v[0];
  for (size_t i = 1; i < v.size(); ++i) volume -= v[i];
  return volume;
}

// Every invariant of the contract in generate.hpp.
void expect_valid_output(const io::SurfaceData& s, const io::MeshData& out, double volume) {
  const size_t ns = s.xyz.size() / 3;
  ASSERT_GE(out.xyz.size(), s.xyz.size());
  EXPECT_TRUE(std::equal(s.xyz.begin(), s.xyz.end(), out.xyz.begin()))
      << "surface nodes are not bit-identical";
  EXPECT_EQ(out.tris, s.tris);
  const std::vector<int32_t> tags =
      s.tri_tags.empty() ? std::vector<int32_t>(s.tris.size() / 3, 0) : s.tri_tags;
  EXPECT_EQ(out.tri_tags, tags);
  TetMesh m = TetMesh::from_arrays(out.xyz, out.tets, out.tet_refs);
  EXPECT_FALSE(m.reoriented());
  m.set_boundary_triangles(out.tris, out.tri_tags);
  const MeshCheck check = m.check();
  EXPECT_TRUE(check.ok) << check.message;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
  EXPECT_NEAR(m.total_volume(), volume, 1e-10 * volume);
  // The hull of the mesh is exactly the surface: every hull face is an input triangle with
  // its tag, and no input triangle is interior to one part.
  std::vector<int32_t> tris, face_tags;
  m.boundary_faces(tris, face_tags);
  std::set<std::pair<FaceKey, int32_t>> wanted, got;
  for (size_t i = 0; i < s.tris.size() / 3; ++i)
    wanted.insert({sorted_face(s.tris[3 * i], s.tris[3 * i + 1], s.tris[3 * i + 2]), tags[i]});
  for (size_t i = 0; i < tris.size() / 3; ++i)
    got.insert({sorted_face(tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]), face_tags[i]});
  EXPECT_EQ(got, wanted);
  // No Steiner point on the surface: every boundary face uses surface nodes only.
  for (int32_t v : tris) EXPECT_LT(v, static_cast<int32_t>(ns));
}

io::SurfaceData load(const std::string& relative) { return io::read_surface(kData + relative); }

struct SurfaceCase {
  const char* path;
  const char* tags;
};

class GenerateSeed : public ::testing::TestWithParam<SurfaceCase> {};

TEST_P(GenerateSeed, RecoversEveryTriangleAndFillsTheEnclosedVolume) {
  io::SurfaceData s = load(GetParam().path);
  if (GetParam().tags[0])
    s.tri_tags = surface::read_tags(kData + GetParam().tags, s.tris.size() / 3);
  GenerateOptions options;
  options.optimize = false;
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, options, &report);
  expect_valid_output(s, out, domain_volume(s));
  EXPECT_EQ(report.tets, static_cast<int64_t>(out.tets.size() / 4));
  EXPECT_GT(report.interior_points, 0);
  EXPECT_GE(report.stages.size(), 6u);
}

// S00 was recovered but had 171 flat tets (max WCN 4.8e12 against its bound of 50.46): Steiner
// points a hair off the faces, and refinement splits that made their flat tets ever flatter.
TEST(Generate, NetgenPart1ReachesItsSurfaceBound_S00FlatTetsUnderTheTopFace) {
  const io::SurfaceData s = load("S00_netgen_part1/netgen_part1.off");
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, GenerateOptions{}, &report);
  expect_valid_output(s, out, domain_volume(s));
  const quality::SurfaceBound bound =
      quality::surface_wcn_bound(s.xyz.data(), s.tris.data(), s.tris.size() / 3);
  EXPECT_GT(bound.bound, 50.0);
  // At the bound (to the apex moves' 1e-6 least gain): the two needle tets' interior apexes
  // are moved to their faces' best apexes (50.4843 before the apex moves).
  EXPECT_LT(report.max_wcn, (1 + 2e-6) * bound.bound);
  EXPECT_GT(report.min_dihedral_deg, 0.5);
}

// S01 from its .off (the .stl's node order recovered otherwise): the interior Steiner points
// of recovery went nearer the z = 5 face with each one (down to 5e-7), and the surface
// Steiner points suppressed among them stayed 2e-7 under it: tets of WCN 1.8e7 at the end.
TEST(Generate, NetgenHingeReachesItsSurfaceBound_S01FlatTetsUnderThePlane) {
  const io::SurfaceData s = load("S01_netgen_hinge/netgen_hinge.off");
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, GenerateOptions{}, &report);
  expect_valid_output(s, out, domain_volume(s));
  const quality::SurfaceBound bound =
      quality::surface_wcn_bound(s.xyz.data(), s.tris.data(), s.tris.size() / 3);
  EXPECT_GT(bound.bound, 60.0);
  // Within 2e-4 of the bound: the apex moves take the needle tets' apexes to their faces'
  // best apexes (67.4175 before them). Not to the bound itself: triangles 968 and 969 share
  // their 0.44 edge, and the best fan of tets around it found (3 tets) is at 67.009.
  EXPECT_LT(report.max_wcn, 1.0002 * bound.bound);
  EXPECT_GT(report.min_dihedral_deg, 0.5);
  // No node but the surface's within 1e-4 of the z = 5 plane, under the face.
  const size_t surface_nodes = s.xyz.size() / 3;
  for (size_t v = surface_nodes; v < out.xyz.size() / 3; ++v) {
    const double x = out.xyz[3 * v], y = out.xyz[3 * v + 1], z = out.xyz[3 * v + 2];
    if (x > 25 && x < 40 && y > 15 && y < 19) {
      EXPECT_GT(std::fabs(z - 5), 1e-4) << "node " << v;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedSurfaces, GenerateSeed,
                         ::testing::Values(SurfaceCase{"S02_npm_bunny/npm_bunny.off", ""},
                                           SurfaceCase{"S03_spot/spot.off", ""}),
                         [](const ::testing::TestParamInfo<SurfaceCase>& info) {
                           return std::string(info.param.path).substr(0, 3);  // "S02", "S03"
                         });

TEST(Generate, OptimizedBunnyKeepsTheContractAndImproves) {
  const io::SurfaceData s = load("S02_npm_bunny/npm_bunny.off");
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, GenerateOptions{}, &report);
  expect_valid_output(s, out, domain_volume(s));
  EXPECT_LE(report.optimize.final_max_cost, report.optimize.initial_max_cost);
  EXPECT_GT(report.max_wcn, 1.0);
  EXPECT_GT(report.min_dihedral_deg, 0.0);
}

TEST(Generate, DeterministicForASeed) {
  const io::SurfaceData s = load("S02_npm_bunny/npm_bunny.off");
  GenerateOptions options;
  options.optimize = false;
  const io::MeshData a = generate_mesh(s, nullptr, options);
  const io::MeshData b = generate_mesh(s, nullptr, options);
  EXPECT_EQ(a.xyz, b.xyz);
  EXPECT_EQ(a.tets, b.tets);
}

TEST(Generate, UniformSizingGivesMorePointsWhenSmaller) {
  const io::SurfaceData s = load("S02_npm_bunny/npm_bunny.off");
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = s.xyz[k];
  for (size_t i = 0; i < s.xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], s.xyz[i]);
    hi[i % 3] = std::max(hi[i % 3], s.xyz[i]);
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  GenerateOptions options;
  options.optimize = false;
  const sizing::UniformSizing coarse(extent / 10), fine(extent / 20);
  GenerateReport rc, rf;
  const io::MeshData a = generate_mesh(s, &coarse, options, &rc);
  const io::MeshData b = generate_mesh(s, &fine, options, &rf);
  expect_valid_output(s, a, domain_volume(s));
  expect_valid_output(s, b, domain_volume(s));
  EXPECT_GT(rf.interior_points, rc.interior_points);
}

// The boundary of the box [lo, hi] as 12 triangles, normals outward (or inward: a cavity).
void add_box(io::SurfaceData& s, double lo, double hi, bool inward) {
  const int32_t base = static_cast<int32_t>(s.xyz.size() / 3);
  for (int c = 0; c < 8; ++c)
    s.xyz.insert(s.xyz.end(), {c & 1 ? hi : lo, c & 2 ? hi : lo, c & 4 ? hi : lo});
  // Quads of corner bits, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    const int32_t t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
    for (int k = 0; k < 6; k += 3) {
      s.tris.push_back(base + t[k]);
      s.tris.push_back(base + (inward ? t[k + 2] : t[k + 1]));
      s.tris.push_back(base + (inward ? t[k + 1] : t[k + 2]));
    }
  }
}

// A unit icosphere subdivided `levels` times, centred at the origin, normals inward (a
// cavity), coordinates rounded to 8 digits like S07's.
void add_inward_icosphere(io::SurfaceData& s, int levels) {
  const int32_t base = static_cast<int32_t>(s.xyz.size() / 3);
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<double> v = {-1, g,  0,  1, g, 0,  -1, -g, 0,  1, -g, 0, 0,  -1, g,  0,  1, g,
                           0,  -1, -g, 0, 1, -g, g,  0,  -1, g, 0,  1, -g, 0,  -1, -g, 0, 1};
  std::vector<int32_t> t = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                            4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                            6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  auto normalize = [&v](size_t i) {
    const double n =
        std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
    for (int k = 0; k < 3; ++k) v[3 * i + k] /= n;
  };
  for (size_t i = 0; i < 12; ++i) normalize(i);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int32_t, int32_t>, int32_t> mid;
    auto midpoint = [&](int32_t a, int32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      for (int k = 0; k < 3; ++k) v.push_back(0.5 * (v[3 * a + k] + v[3 * b + k]));
      const int32_t id = static_cast<int32_t>(v.size() / 3 - 1);
      normalize(id);
      mid[key] = id;
      return id;
    };
    std::vector<int32_t> next;
    for (size_t i = 0; i < t.size(); i += 3) {
      const int32_t a = t[i], b = t[i + 1], c = t[i + 2];
      const int32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    t.swap(next);
  }
  for (double& x : v) x = std::round(x * 1e8) / 1e8;
  s.xyz.insert(s.xyz.end(), v.begin(), v.end());
  for (size_t i = 0; i < t.size(); i += 3)  // reversed: the normals point to the centre
    s.tris.insert(s.tris.end(), {base + t[i], base + t[i + 2], base + t[i + 1]});
}

// S07 (a cube of 8 nodes around a cavity sphere of 8,990) stayed in boundary recovery for
// more than 10 minutes. With the box corners a 10% gap away from the cube, edges from them
// to the sphere's nodes pierced every cube triangle, which then took Steiner points (and a
// corner's star grew to thousands of tets). The cube's faces are hull faces: with the box
// far away, they need only flips of their diagonals, and no Steiner point at all.
TEST(Generate, CubeAroundAFineSphereRecoversByFlips_S07CubeFacesPiercedFromTheBox) {
  io::SurfaceData s;
  add_box(s, -1.5, 1.5, false);
  add_inward_icosphere(s, 2);
  const surface::SurfaceInfo info = surface::check_surface(s);
  ASSERT_EQ(info.shells, 2);
  const double volume = 27.0 + std::min(info.shell_volume[0], info.shell_volume[1]);
  GenerateOptions options;
  options.optimize = false;
  const sizing::UniformSizing h(0.4);
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, &h, options, &report);
  expect_valid_output(s, out, volume);
  EXPECT_EQ(report.steiner_points, 0);
  EXPECT_EQ(report.recovered_with_steiner, 0);
  EXPECT_EQ(report.recovered_by_flips, report.missing_after_insertion);
  EXPECT_GT(report.interior_points, 0);
}

// Generation's final stage is the max-only optimizer and then whole-mesh distribution
// rounds (the lexicographic optimizer cost 3-8x as much on S02, S03 and S05 for a median
// lower by 0.003-0.01): the rounds must keep the max and lower the middle.
TEST(Generate, FinalDistributionRoundsKeepTheMaxAndLowerTheMedian) {
  io::SurfaceData s;
  add_box(s, -1.5, 1.5, false);
  add_inward_icosphere(s, 2);
  const double volume = 27.0 + std::min(surface::check_surface(s).shell_volume[0],
                                        surface::check_surface(s).shell_volume[1]);
  const sizing::UniformSizing h(0.8);
  GenerateOptions none;
  none.final_distribution_rounds = 0;
  GenerateReport report_none, report_rounds;
  const io::MeshData a = generate_mesh(s, &h, none, &report_none);
  const io::MeshData b = generate_mesh(s, &h, GenerateOptions{}, &report_rounds);
  expect_valid_output(s, a, volume);
  expect_valid_output(s, b, volume);
  ASSERT_GT(GenerateOptions{}.final_distribution_rounds, 0);
  EXPECT_EQ(GenerateOptions{}.optimize_options.objective,
            static_cast<int>(OptimizeObjective::kMaxOnly));
  const auto qa = quality::mesh_quality(a.xyz.data(), static_cast<int64_t>(a.xyz.size() / 3),
                                        a.tets.data(), static_cast<int64_t>(a.tets.size() / 4));
  const auto qb = quality::mesh_quality(b.xyz.data(), static_cast<int64_t>(b.xyz.size() / 3),
                                        b.tets.data(), static_cast<int64_t>(b.tets.size() / 4));
  // The rounds hold the max the optimizer left (and the apex stages after them only lower
  // it). The two runs' final maxima are not compared: the apex points' tries start from
  // different meshes, so either run may end lower.
  EXPECT_LE(qb.wcn.max, report_rounds.optimize.final_max_wcn * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(report_rounds.optimize.final_max_wcn, report_none.optimize.final_max_wcn);
  EXPECT_LT(qb.wcn.median, qa.wcn.median);
  EXPECT_GT(report_rounds.optimize.distribution_moves, report_none.optimize.distribution_moves);
  GenerateOptions negative;
  negative.final_distribution_rounds = -1;
  EXPECT_THROW(generate_mesh(s, &h, negative), Error);
}

// A shell facing into its own interior bounds a hole; a hole point in the material removes
// the rest as well, so nothing is left.
TEST(Generate, CavityIsAHoleAndAHolePointEmptiesItsPart) {
  io::SurfaceData s;
  add_box(s, 0, 3, false);
  add_box(s, 1, 2, true);
  const surface::SurfaceInfo info = surface::check_surface(s);
  ASSERT_EQ(info.shells, 2);
  ASSERT_NEAR(info.shell_volume[0] + info.shell_volume[1], 26.0, 1e-12);
  GenerateOptions options;
  options.optimize = false;
  const io::MeshData out = generate_mesh(s, nullptr, options);
  expect_valid_output(s, out, 26.0);
  options.holes.push_back({0.5, 0.5, 0.5});
  try {
    generate_mesh(s, nullptr, options);
    ADD_FAILURE() << "expected an error: nothing left to mesh";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidMesh);
    EXPECT_NE(std::string(e.what()).find("no volume"), std::string::npos) << e.what();
  }
  // A hole point inside the cavity changes nothing: that part is outside already.
  options.holes = {{1.5, 1.5, 1.5}};
  const io::MeshData same = generate_mesh(s, nullptr, options);
  EXPECT_EQ(same.tets, out.tets);
}

// Cart3D's convention (S04): the body's shell faces outward too; it is excluded by parity.
// A region point in the fluid labels every tet.
TEST(Generate, RegionPointLabelsItsPart) {
  io::SurfaceData s = load("S04_cape_bullet_farfield/cape_bullet_farfield.off");
  s.tri_tags = surface::read_tags(kData + "S04_cape_bullet_farfield/cape_bullet_farfield.tags",
                                  s.tris.size() / 3);
  GenerateOptions options;
  options.optimize = false;
  options.regions.push_back({{90, 90, 90}, 7});
  // A coarse uniform field (the farfield box is 200 wide) keeps the interior small.
  const sizing::UniformSizing coarse(25.0);
  const io::MeshData out = generate_mesh(s, &coarse, options);
  ASSERT_FALSE(out.tet_refs.empty());
  for (int32_t r : out.tet_refs) ASSERT_EQ(r, 7);
  expect_valid_output(s, out, domain_volume(s));
}

// S04's bullet is strips of 3:1 right triangles: one interior node serves several faces, and
// the optimizer left 104 tets at the same compromise, WCN 2.1385 (each face's own bound is
// 1.6094). Points at the faces' best apexes, then the local cycle, bring it under 2.
TEST(Generate, BulletFarfieldEndsBelowWcn2_S04PlateauOverTheStrips) {
  io::SurfaceData s = load("S04_cape_bullet_farfield/cape_bullet_farfield.off");
  s.tri_tags = surface::read_tags(kData + "S04_cape_bullet_farfield/cape_bullet_farfield.tags",
                                  s.tris.size() / 3);
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, GenerateOptions{}, &report);
  expect_valid_output(s, out, domain_volume(s));
  EXPECT_GT(report.apex_points, 0);
  EXPECT_LE(report.max_wcn, 2.0);
}

TEST(Generate, CancelFromProgressStopsWithKCancelled) {
  const io::SurfaceData s = load("S02_npm_bunny/npm_bunny.off");
  std::vector<std::string> seen;
  const GenerateProgressFn progress = [&](const GenerateProgress& p) {
    seen.push_back(p.stage);
    return std::string(p.stage) == "recovery";
  };
  try {
    generate_mesh(s, nullptr, GenerateOptions{}, nullptr, progress);
    ADD_FAILURE() << "expected kCancelled";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kCancelled);
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), "recovery");
  EXPECT_EQ(seen.front(), "check");
}

// A closed tetrahedron surface, then broken in each way check_surface refuses.
io::SurfaceData tetrahedron() {
  io::SurfaceData s;
  s.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.tris = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
  return s;
}

void expect_invalid(const io::SurfaceData& s, const std::string& needle) {
  try {
    generate_mesh(s, nullptr, GenerateOptions{});
    ADD_FAILURE() << "expected kInvalidMesh (" << needle << ")";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidMesh) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Generate, TetrahedronSurfaceGivesOneTetOrMore) {
  const io::SurfaceData s = tetrahedron();
  const io::MeshData out = generate_mesh(s, nullptr, GenerateOptions{});
  expect_valid_output(s, out, 1.0 / 6.0);
}

TEST(Generate, BadSurfacesAreRefusedNamingTriangles) {
  io::SurfaceData open = tetrahedron();
  open.tris.resize(9);
  open.xyz.insert(open.xyz.end(), {2, 2, 2});
  open.tris.insert(open.tris.end(), {0, 1, 4});
  expect_invalid(open, "triangle");
  io::SurfaceData flipped = tetrahedron();
  std::swap(flipped.tris[1], flipped.tris[2]);
  expect_invalid(flipped, "triangle");
  io::SurfaceData degenerate = tetrahedron();
  degenerate.tris[2] = degenerate.tris[1];
  expect_invalid(degenerate, "triangle");
  // Two tetrahedra pierced through each other.
  io::SurfaceData crossing = tetrahedron();
  const std::vector<double> shifted = {0.2, 0.2, -0.5, 1.2, 0.2, 0.5, 0.2, 1.2, 0.5, 0.2, 0.2, 1.5};
  crossing.xyz.insert(crossing.xyz.end(), shifted.begin(), shifted.end());
  for (int k = 0; k < 12; ++k) crossing.tris.push_back(crossing.tris[k] + 4);
  expect_invalid(crossing, "intersect");
  // Non-manifold: a third triangle on one edge.
  io::SurfaceData fin = tetrahedron();
  fin.xyz.insert(fin.xyz.end(), {-1, -1, 0.5});
  fin.tris.insert(fin.tris.end(), {0, 1, 4});
  expect_invalid(fin, "edge");
}

TEST(Generate, BadOptionsAreInvalidArguments) {
  GenerateOptions options;
  options.feature_angle_deg = -1;
  EXPECT_THROW(generate_mesh(tetrahedron(), nullptr, options), Error);
  options = GenerateOptions{};
  options.holes.push_back({NAN, 0, 0});
  try {
    generate_mesh(tetrahedron(), nullptr, options);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
  }
}

TEST(Generate, TetGenMesherKeepsTheContractOrIsUnsupported) {
  const io::SurfaceData s = load("S02_npm_bunny/npm_bunny.off");
  GenerateOptions options;
  options.mesher = Mesher::kTetGen;
#if TETMESH_HAVE_TETGEN
  GenerateReport report;
  const io::MeshData out = generate_mesh(s, nullptr, options, &report);
  expect_valid_output(s, out, domain_volume(s));
#else
  try {
    generate_mesh(s, nullptr, options);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kUnsupported);
  }
#endif
}

TEST(SimplyPartitioned, CentreNodeOfASplitTetIsRemoved) {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.25, 0.25, 0.25};
  const std::vector<int32_t> tets = {4, 1, 2, 3, 0, 4, 2, 3, 0, 1, 4, 3, 0, 1, 2, 4};
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  ASSERT_TRUE(m.check().ok);
  EXPECT_EQ(remove_simply_partitioned(m), 1);
  EXPECT_EQ(m.live_tet_count(), 1);
  EXPECT_NEAR(m.total_volume(), 1.0 / 6.0, 1e-15);
}

TEST(DomainParts, PartsAreSeparatedByBoundaryFaces) {
  // Two tets sharing a face, declared as a boundary triangle: two parts.
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1};
  TetMesh m = TetMesh::from_arrays(xyz, {0, 1, 2, 3, 0, 2, 1, 4}, {});
  EXPECT_EQ(connected_parts(m).count(), 1);
  m.set_boundary_triangles({0, 1, 2}, {5});
  const DomainParts parts = connected_parts(m);
  EXPECT_EQ(parts.count(), 2);
}

}  // namespace
}  // namespace tetmesh::generation
