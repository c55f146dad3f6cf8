// Medit / MMG .sol: scalars, vectors and symmetric tensors round trip exactly; an MMG-style
// size map reads; bad input names file and line.
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using MeditSol = IoTest;

TEST_F(MeditSol, RoundTripsScalarsVectorsAndTensors) {
  SolData sol;
  sol.num_vertices = 3;
  sol.fields.push_back({SolType::kScalar, {0.1, 1e-300, -2.5e-310}});
  sol.fields.push_back({SolType::kVector, {1, 2, 3, 4, 5, 6, 7, 8, 1.0 / 3.0}});
  std::vector<double> tensor;
  for (int i = 0; i < 18; ++i) tensor.push_back(i * 0.7 - 3);
  sol.fields.push_back({SolType::kSymmetricTensor, tensor});
  write_sol(path("f.sol"), sol);
  const SolData back = read_sol(path("f.sol"));
  EXPECT_EQ(back.num_vertices, 3);
  ASSERT_EQ(back.fields.size(), 3u);
  for (size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(back.fields[f].type, sol.fields[f].type);
    EXPECT_EQ(back.fields[f].values, sol.fields[f].values);
  }
  EXPECT_CONTAINS(slurp(path("f.sol")), "SolAtVertices\n3\n3 1 2 3\n");
}

TEST_F(MeditSol, ReadsAnMmgSizeMap) {
  // As MMG writes an isotropic size map (comments and free layout are allowed).
  const std::string p = write("size.sol",
                              "MeshVersionFormatted 2\n\nDimension 3\n\n# sizes\nSolAtVertices\n4\n"
                              "1 1\n0.5\n0.25\n 0.125 0.0625\n\nEnd\n");
  const SolData sol = read_sol(p);
  ASSERT_EQ(sol.fields.size(), 1u);
  EXPECT_EQ(sol.fields[0].type, SolType::kScalar);
  EXPECT_EQ(sol.fields[0].values, (std::vector<double>{0.5, 0.25, 0.125, 0.0625}));
  EXPECT_EQ(sol_components(SolType::kSymmetricTensor), 6);
}

TEST_F(MeditSol, BadInputNamesFileAndLine) {
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n";
  std::string p = write("a.sol", head + "2\n1 4\n");
  EXPECT_CONTAINS(error_of([&] { read_sol(p); }), p + ":5: SolAtVertices: field type 4 not");
  p = write("b.sol", head + "1000000000\n1 3\n1 2 3\n");
  EXPECT_CONTAINS(error_of([&] { read_sol(p); }), p + ":4: SolAtVertices: count 1000000000 needs");
  p = write("c.sol", head + "2\n1 1\n1.5\nnan\n");
  EXPECT_CONTAINS(error_of([&] { read_sol(p); }), p + ":7: SolAtVertices: non-finite");
  p = write("d.sol", "MeshVersionFormatted 2\nDimension 2\n");
  EXPECT_CONTAINS(error_of([&] { read_sol(p); }), p + ":2: Dimension 2 not supported");
  p = write("e.sol", "MeshVersionFormatted 2\nDimension 3\nEnd\n");
  EXPECT_CONTAINS(error_of([&] { read_sol(p); }), p + ": no SolAtVertices");
  SolData bad;
  bad.num_vertices = 2;
  bad.fields.push_back({SolType::kVector, {1, 2, 3}});
  EXPECT_CONTAINS(error_of([&] { write_sol(path("w.sol"), bad); }, Status::kInvalidArgument),
                  "field 0 has 3 values, expected 6");
}

}  // namespace
}  // namespace tetmesh::io::test
