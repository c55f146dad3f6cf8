// Dispatch by extension and the file helpers shared by the format readers and writers.
#include "io/mesh_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "common/status.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace detail {

std::string read_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before we can refuse it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) io_fail("cannot open '" + path + "' for reading: " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    io_fail("cannot read '" + path + "': " + std::strerror(err));
  }
  // Devices, pipes and sockets can be endless (/dev/zero): only a regular file has a size
  // that bounds every line, token and count of the parsers.
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    io_fail("cannot read '" + path +
            "': " + (S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file"));
  }
  std::string data;
  const size_t size = static_cast<size_t>(st.st_size);
  data.resize(size);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, data.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      io_fail("cannot read '" + path + "': " + std::strerror(err));
    }
    if (n == 0) break;  // shrank while being read
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  data.resize(done);  // a file growing meanwhile is read up to its size at open
  return data;
}

bool is_regular_file(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

void write_file(const std::string& path, std::string_view data) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) io_fail("cannot open '" + path + "' for writing: " + std::strerror(errno));
  const bool ok = std::fwrite(data.data(), 1, data.size(), f) == data.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    const int close_err = ok ? errno : err;
    std::remove(path.c_str());
    io_fail("cannot write '" + path + "': " + std::strerror(close_err));
  }
}

bool file_exists(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::fclose(f);
  return true;
}

std::string quote(std::string_view token) {
  std::string s = "'";
  const size_t n = token.size() < 40 ? token.size() : 40;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    s.push_back(c >= 32 && c < 127 ? static_cast<char>(c) : '?');
  }
  if (n < token.size()) s += "...";
  return s + "'";
}

std::string extension_of(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return ext;
}

namespace {

[[noreturn]] void invalid(const std::string& path, const std::string& what) {
  throw Error(Status::kInvalidArgument, "cannot write '" + path + "': " + what);
}

void check_indices(const std::string& path, const std::vector<int32_t>& ids, size_t per_item,
                   const char* what, size_t num_nodes) {
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0 || static_cast<size_t>(ids[i]) >= num_nodes) {
      invalid(path, std::string(what) + " " + std::to_string(i / per_item) + ": node index " +
                        std::to_string(ids[i]) + " out of range [0, " + std::to_string(num_nodes) +
                        ")");
    }
  }
}

}  // namespace

void check_writable(const std::string& path, const MeshData& mesh) {
  if (mesh.xyz.size() % 3 != 0) invalid(path, "xyz size is not a multiple of 3");
  if (mesh.tets.size() % 4 != 0) invalid(path, "tets size is not a multiple of 4");
  if (mesh.tris.size() % 3 != 0) invalid(path, "tris size is not a multiple of 3");
  if (!mesh.tet_refs.empty() && mesh.tet_refs.size() != mesh.tets.size() / 4) {
    invalid(path, "tet_refs must be empty or hold one value per tet");
  }
  if (!mesh.tri_tags.empty() && mesh.tri_tags.size() != mesh.tris.size() / 3) {
    invalid(path, "tri_tags must be empty or hold one value per triangle");
  }
  const size_t nv = mesh.xyz.size() / 3;
  const size_t kMax = static_cast<size_t>(INT32_MAX);
  if (nv > kMax || mesh.tets.size() / 4 > kMax || mesh.tris.size() / 3 > kMax ||
      mesh.fixed_nodes.size() > kMax) {
    invalid(path, "more than 2^31-1 nodes or elements");
  }
  for (size_t i = 0; i < mesh.xyz.size(); ++i) {
    if (!std::isfinite(mesh.xyz[i])) {
      invalid(path, "node " + std::to_string(i / 3) + " has a non-finite coordinate");
    }
  }
  check_indices(path, mesh.tets, 4, "tet", nv);
  check_indices(path, mesh.tris, 3, "triangle", nv);
  check_indices(path, mesh.fixed_nodes, 1, "fixed node", nv);
}

}  // namespace detail

namespace {

constexpr const char* kMeshFormats =
    "supported: .mesh, .meshb, TetGen .node/.ele/.face (or their base name), .vtu, .msh, .su2, "
    ".ugrid, .b8.ugrid, .lb8.ugrid, .cgns";
constexpr const char* kSurfaceFormats = "supported: .off, .stl, .obj, .mesh, .meshb";

}  // namespace

Format format_from_path(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  if (ext == ".mesh") return Format::kMedit;
  if (ext == ".meshb") return Format::kMeditBinary;
  if (ext == ".node" || ext == ".ele" || ext == ".face") return Format::kTetgen;
  if (ext == ".vtu") return Format::kVtu;
  if (ext == ".off") return Format::kOff;
  if (ext == ".stl") return Format::kStl;
  if (ext == ".obj") return Format::kObj;
  if (ext == ".msh") return Format::kGmsh;
  if (ext == ".su2") return Format::kSu2;
  if (ext == ".cgns") return Format::kCgns;
  if (ext == ".sol") return Format::kMeditSolution;
  if (ext == ".ugrid") {
    const std::string stem = detail::extension_of(path.substr(0, path.size() - ext.size()));
    if (stem == ".lb8") return Format::kUgridLittle;
    if (stem == ".b8") return Format::kUgridBig;
    return Format::kUgrid;
  }
  // TetGen base names such as "mesh.1" carry no known extension.
  if (detail::file_exists(path + ".node")) return Format::kTetgen;
  return Format::kUnknown;
}

namespace {

MeshData read_mesh_unguarded(const std::string& path) {
  switch (format_from_path(path)) {
    case Format::kMedit:
      return detail::parse_medit_ascii(path, detail::read_file(path), true);
    case Format::kMeditBinary:
      return detail::parse_medit_binary(path, detail::read_file(path), true);
    case Format::kTetgen:
      return detail::read_tetgen(path);
    case Format::kVtu:
      return read_vtu(path);
    case Format::kGmsh:
      return read_gmsh(path);
    case Format::kSu2:
      return read_su2(path);
    case Format::kUgrid:
    case Format::kUgridBig:
    case Format::kUgridLittle:
      return read_ugrid(path);
    case Format::kCgns:
      return read_cgns(path);
    case Format::kMeditSolution:
      detail::io_fail("cannot read '" + path +
                      "' as a volume mesh: .sol holds nodal fields (use read_sol); " +
                      kMeshFormats);
    case Format::kOff:
    case Format::kStl:
    case Format::kObj:
      detail::io_fail("cannot read '" + path +
                      "' as a volume mesh: it is a surface format (use read_surface); " +
                      kMeshFormats);
    case Format::kUnknown:
      break;
  }
  detail::io_fail("cannot read '" + path + "': unknown mesh file extension; " + kMeshFormats);
}

void write_mesh_unguarded(const std::string& path, const MeshData& mesh) {
  switch (format_from_path(path)) {
    case Format::kMedit:
      return detail::write_medit_ascii(path, mesh);
    case Format::kMeditBinary:
      return detail::write_medit_binary(path, mesh);
    case Format::kTetgen:
      return detail::write_tetgen(path, mesh);
    case Format::kVtu:
      return write_vtu(path, mesh, {});
    case Format::kGmsh:
      return write_gmsh(path, mesh, GmshWriteOptions{});
    case Format::kSu2:
      return write_su2(path, mesh);
    case Format::kUgrid:
    case Format::kUgridBig:
    case Format::kUgridLittle:
      return write_ugrid(path, mesh);
    case Format::kCgns:
      return write_cgns(path, mesh);
    case Format::kMeditSolution:
    case Format::kOff:
    case Format::kStl:
    case Format::kObj:
    case Format::kUnknown:
      break;
  }
  detail::io_fail("cannot write '" + path + "': unknown or unsupported mesh file extension; " +
                  kMeshFormats);
}

SurfaceData read_surface_unguarded(const std::string& path) {
  const Format format = format_from_path(path);
  if (format == Format::kMedit || format == Format::kMeditBinary) {
    const std::string bytes = detail::read_file(path);
    MeshData m = format == Format::kMedit ? detail::parse_medit_ascii(path, bytes, false)
                                          : detail::parse_medit_binary(path, bytes, false);
    SurfaceData s;
    s.xyz = std::move(m.xyz);
    s.tris = std::move(m.tris);
    s.tri_tags = std::move(m.tri_tags);
    return s;
  }
  if (format == Format::kOff) return detail::parse_off(path, detail::read_file(path));
  if (format == Format::kStl) return detail::parse_stl(path, detail::read_file(path));
  if (format == Format::kObj) return detail::parse_obj(path, detail::read_file(path));
  detail::io_fail("cannot read '" + path + "' as a surface: unknown or unsupported extension; " +
                  kSurfaceFormats);
}

}  // namespace

MeshData read_mesh(const std::string& path) {
  return detail::out_of_memory_as_error(path, [&] { return read_mesh_unguarded(path); });
}

void write_mesh(const std::string& path, const MeshData& mesh) {
  detail::out_of_memory_as_error(path, [&] { write_mesh_unguarded(path, mesh); });
}

SurfaceData read_surface(const std::string& path) {
  return detail::out_of_memory_as_error(path, [&] { return read_surface_unguarded(path); });
}

}  // namespace tetmesh::io
