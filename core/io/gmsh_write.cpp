// Gmsh .msh writer, versions 2.2 and 4.1, ASCII or binary (host byte order, as Gmsh does).
// One surface entity per triangle tag and one volume entity per region, each carrying the
// tag as its physical group (none for 0); node and element tags are 1-based and compact.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "io/gmsh_types.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

// Text and binary output through one interface: in ASCII, numbers are separated by spaces
// and `end_record` writes the newline; in binary they are raw bytes.
class MshOut {
 public:
  explicit MshOut(bool binary) : binary_(binary) {}
  void text(const std::string& s) { w_.put(s); }
  void i32(int64_t v) {
    if (binary_) {
      raw(static_cast<int32_t>(v));
    } else {
      sep();
      w_.put_int(v);
    }
  }
  void size(int64_t v) {
    if (binary_) {
      raw(static_cast<uint64_t>(v));
    } else {
      sep();
      w_.put_int(v);
    }
  }
  void real(double v) {
    if (binary_) {
      raw(v);
    } else {
      sep();
      w_.put_double(v);
    }
  }
  void end_record() {
    if (!binary_) w_.put('\n');
    first_ = true;
  }
  // Binary data ends with a newline before the $End line.
  void end_data() {
    if (binary_) w_.put('\n');
  }
  void reserve(size_t n) { w_.reserve(n); }
  std::string_view str() const { return w_.str(); }

 private:
  template <typename T>
  void raw(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    w_.put(std::string_view(b, sizeof(T)));
  }
  void sep() {
    if (!first_) w_.put(' ');
    first_ = false;
  }
  bool binary_;
  bool first_ = true;
  detail::TextWriter w_;
};

struct Groups {
  std::map<int32_t, int> surface_of_tag;    // tag -> entity 1..S
  std::map<int32_t, int> volume_of_region;  // region -> entity 1..V
};

void put_physical_names(MshOut& out, const MeshData& mesh, const Groups& g) {
  std::vector<std::pair<int, std::pair<int32_t, std::string>>> names;
  auto collect = [&](int dim, const std::map<int32_t, int>& used,
                     const std::map<int32_t, std::string>& given) {
    for (const auto& [tag, entity] : used) {
      (void)entity;
      if (tag == 0) continue;
      const auto it = given.find(tag);
      if (it == given.end()) continue;
      std::string name = it->second;
      for (char& c : name) {
        if (c == '"' || c == '\n' || c == '\r') c = '_';
      }
      names.push_back({dim, {tag, name}});
    }
  };
  collect(2, g.surface_of_tag, mesh.tag_names);
  collect(3, g.volume_of_region, mesh.region_names);
  if (names.empty()) return;
  out.text("$PhysicalNames\n" + std::to_string(names.size()) + "\n");
  for (const auto& [dim, tn] : names) {
    out.text(std::to_string(dim) + " " + std::to_string(tn.first) + " \"" + tn.second + "\"\n");
  }
  out.text("$EndPhysicalNames\n");
}

void put_format(MshOut& out, const char* version, bool binary) {
  out.text(std::string("$MeshFormat\n") + version + (binary ? " 1 8\n" : " 0 8\n"));
  if (binary) {
    const int32_t one = 1;
    char b[4];
    std::memcpy(b, &one, 4);
    out.text(std::string(b, 4) + "\n");
  }
  out.text("$EndMeshFormat\n");
}

void write_v22(MshOut& out, const MeshData& mesh, const Groups& g, bool binary) {
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  out.text("$Nodes\n" + std::to_string(nv) + "\n");
  for (size_t i = 0; i < nv; ++i) {
    out.i32(static_cast<int64_t>(i + 1));
    for (int k = 0; k < 3; ++k) out.real(mesh.xyz[3 * i + k]);
    out.end_record();
  }
  out.end_data();
  out.text("$EndNodes\n$Elements\n" + std::to_string(nf + nt) + "\n");
  int64_t id = 1;
  auto block = [&](int type, size_t count, const std::vector<int32_t>& nodes, int per,
                   const std::vector<int32_t>& tags, const std::map<int32_t, int>& entity_of) {
    if (count == 0) return;
    if (binary) {
      out.i32(type);
      out.i32(static_cast<int64_t>(count));
      out.i32(2);
    }
    for (size_t i = 0; i < count; ++i) {
      const int32_t tag = tags.empty() ? 0 : tags[i];
      out.i32(id++);
      if (!binary) {
        out.i32(type);
        out.i32(2);
      }
      out.i32(tag);
      out.i32(entity_of.at(tag));
      for (int k = 0; k < per; ++k) out.i32(nodes[per * i + k] + int64_t{1});
      out.end_record();
    }
  };
  block(kGmshTriangle, nf, mesh.tris, 3, mesh.tri_tags, g.surface_of_tag);
  block(kGmshTetrahedron, nt, mesh.tets, 4, mesh.tet_refs, g.volume_of_region);
  out.end_data();
  out.text("$EndElements\n");
}

void write_v41(MshOut& out, const MeshData& mesh, const Groups& g) {
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.xyz[3 * i + k];
      lo[k] = i == 0 || x < lo[k] ? x : lo[k];
      hi[k] = i == 0 || x > hi[k] ? x : hi[k];
    }
  }
  out.text("$Entities\n");
  out.size(0);
  out.size(0);
  out.size(static_cast<int64_t>(g.surface_of_tag.size()));
  out.size(static_cast<int64_t>(g.volume_of_region.size()));
  out.end_record();
  for (const std::map<int32_t, int>* entities : {&g.surface_of_tag, &g.volume_of_region}) {
    for (const auto& [tag, entity] : *entities) {
      out.i32(entity);
      for (int k = 0; k < 3; ++k) out.real(lo[k]);
      for (int k = 0; k < 3; ++k) out.real(hi[k]);
      out.size(tag != 0 ? 1 : 0);
      if (tag != 0) out.i32(tag);
      out.size(0);  // bounding entities: none recorded
      out.end_record();
    }
  }
  out.end_data();
  out.text("$EndEntities\n$Nodes\n");
  // All nodes on the first volume entity.
  out.size(1);
  out.size(static_cast<int64_t>(nv));
  out.size(nv ? 1 : 0);
  out.size(static_cast<int64_t>(nv));
  out.end_record();
  out.i32(3);
  out.i32(1);
  out.i32(0);
  out.size(static_cast<int64_t>(nv));
  out.end_record();
  for (size_t i = 0; i < nv; ++i) {
    out.size(static_cast<int64_t>(i + 1));
    out.end_record();
  }
  for (size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) out.real(mesh.xyz[3 * i + k]);
    out.end_record();
  }
  out.end_data();
  out.text("$EndNodes\n$Elements\n");
  // One block per run of equal tags, so that the element order survives a round trip.
  struct Block {
    int entity;
    size_t begin, end;
  };
  auto runs = [](size_t n, const std::vector<int32_t>& tags, const std::map<int32_t, int>& of) {
    std::vector<Block> out;
    for (size_t i = 0; i < n; ++i) {
      const int entity = of.at(tags.empty() ? 0 : tags[i]);
      if (out.empty() || out.back().entity != entity) out.push_back({entity, i, i});
      out.back().end = i + 1;
    }
    return out;
  };
  const std::vector<Block> tri_blocks = runs(nf, mesh.tri_tags, g.surface_of_tag);
  const std::vector<Block> tet_blocks = runs(nt, mesh.tet_refs, g.volume_of_region);
  out.size(static_cast<int64_t>(tri_blocks.size() + tet_blocks.size()));
  out.size(static_cast<int64_t>(nf + nt));
  out.size(nf + nt ? 1 : 0);
  out.size(static_cast<int64_t>(nf + nt));
  out.end_record();
  int64_t id = 1;
  auto blocks = [&](int dim, int type, const std::vector<Block>& of,
                    const std::vector<int32_t>& nodes, int per) {
    for (const Block& b : of) {
      out.i32(dim);
      out.i32(b.entity);
      out.i32(type);
      out.size(static_cast<int64_t>(b.end - b.begin));
      out.end_record();
      for (size_t i = b.begin; i < b.end; ++i) {
        out.size(id++);
        for (int k = 0; k < per; ++k) out.size(nodes[per * i + k] + int64_t{1});
        out.end_record();
      }
    }
  };
  blocks(2, kGmshTriangle, tri_blocks, mesh.tris, 3);
  blocks(3, kGmshTetrahedron, tet_blocks, mesh.tets, 4);
  out.end_data();
  out.text("$EndElements\n");
}

}  // namespace

void write_gmsh(const std::string& path, const MeshData& mesh, const GmshWriteOptions& options) {
  detail::out_of_memory_as_error(path, [&] {
    if (options.version != 22 && options.version != 41) {
      throw Error(Status::kInvalidArgument, "cannot write '" + path + "': Gmsh version " +
                                                std::to_string(options.version) +
                                                " not supported (22 or 41)");
    }
    detail::check_writable(path, mesh);
    Groups g;
    for (size_t i = 0; i < mesh.tris.size() / 3; ++i) {
      g.surface_of_tag.emplace(mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i], 0);
    }
    for (size_t i = 0; i < mesh.tets.size() / 4; ++i) {
      g.volume_of_region.emplace(mesh.tet_refs.empty() ? 0 : mesh.tet_refs[i], 0);
    }
    if (g.volume_of_region.empty()) g.volume_of_region.emplace(0, 0);  // holds the nodes
    int next = 1;
    for (auto& [tag, entity] : g.surface_of_tag) entity = next++;
    next = 1;
    for (auto& [tag, entity] : g.volume_of_region) entity = next++;

    MshOut out(options.binary);
    out.reserve(mesh.xyz.size() * 24 + mesh.tets.size() * 12 + mesh.tris.size() * 12 + 1024);
    put_format(out, options.version == 22 ? "2.2" : "4.1", options.binary);
    put_physical_names(out, mesh, g);
    if (options.version == 22) {
      write_v22(out, mesh, g, options.binary);
    } else {
      write_v41(out, mesh, g);
    }
    detail::write_file(path, out.str());
  });
}

}  // namespace tetmesh::io
