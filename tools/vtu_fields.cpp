// ASCII VTU writer with cell and point data (see vtu_fields.hpp).
#include "vtu_fields.hpp"

#include <cmath>
#include <cstdio>

namespace tetmesh_cli {

namespace {

// Non-finite values (the WCN of an inverted tet) are written as a large finite number:
// ParaView's ASCII reader refuses "inf".
void write_values(std::FILE* f, const std::string& name, const std::vector<double>& v) {
  std::fprintf(f, "        <DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n",
               name.c_str());
  for (size_t i = 0; i < v.size(); ++i) {
    const double x = std::isfinite(v[i]) ? v[i] : 1e300;
    std::fprintf(f, "%s%.17g", i % 8 == 0 ? "          " : " ", x);
    if (i % 8 == 7 || i + 1 == v.size()) std::fputc('\n', f);
  }
  std::fprintf(f, "        </DataArray>\n");
}

}  // namespace

bool write_vtu_with_fields(const std::string& path, const std::vector<double>& xyz,
                           const std::vector<int32_t>& tets, const NamedValues& cell_fields,
                           const NamedValues& point_fields) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const size_t nnodes = xyz.size() / 3, ntets = tets.size() / 4;
  std::fprintf(f,
               "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
               "  <UnstructuredGrid>\n"
               "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n",
               nnodes, ntets);
  std::fprintf(f, "      <PointData>\n");
  for (const auto& field : point_fields) write_values(f, field.first, field.second);
  std::fprintf(f, "      </PointData>\n      <CellData>\n");
  for (const auto& field : cell_fields) write_values(f, field.first, field.second);
  std::fprintf(f,
               "      </CellData>\n      <Points>\n"
               "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (size_t i = 0; i < nnodes; ++i)
    std::fprintf(f, "          %.17g %.17g %.17g\n", xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  std::fprintf(f,
               "        </DataArray>\n      </Points>\n      <Cells>\n"
               "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t t = 0; t < ntets; ++t)
    std::fprintf(f, "          %d %d %d %d\n", tets[4 * t], tets[4 * t + 1], tets[4 * t + 2],
                 tets[4 * t + 3]);
  std::fprintf(f,
               "        </DataArray>\n"
               "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t t = 0; t < ntets; ++t) std::fprintf(f, "          %zu\n", 4 * (t + 1));
  std::fprintf(f,
               "        </DataArray>\n"
               "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (size_t t = 0; t < ntets; ++t) std::fprintf(f, "          10\n");
  std::fprintf(f,
               "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
               "</VTKFile>\n");
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace tetmesh_cli
