// CGNS through libcgns (the only file that includes it). Reads the first unstructured zone of
// the first base: TETRA_4 sections (one region each, named by the section) and TRI_3
// sections, tagged by the BCs whose point set lists their element ids (FaceCenter or
// CellCenter location, PointRange or PointList) or all of whose nodes are in a Vertex BC.
// Without BCs, each TRI_3 section is a tag. Writes the same layout, one BC per tag.
#include <sys/stat.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "io/io_internal.hpp"
#include "io/mesh_io.hpp"
#include "io/text_reader.hpp"

#ifdef TETMESH_HAVE_CGNS
#include <cgnslib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_set>
#endif

namespace tetmesh::io {

#ifdef TETMESH_HAVE_CGNS

namespace {

// libcgns keeps global state (open files, the last error): one caller at a time.
std::mutex& cgns_mutex() {
  static std::mutex m;
  return m;
}

class CgnsFile {
 public:
  CgnsFile(const std::string& path, int mode) : path_(path) {
    if (cg_open(path.c_str(), mode, &fn_) != CG_OK) {
      fn_ = -1;
      detail::io_fail("cannot open '" + path + "' as CGNS: " + cg_get_error());
    }
  }
  ~CgnsFile() {
    if (fn_ >= 0) cg_close(fn_);
  }
  CgnsFile(const CgnsFile&) = delete;
  CgnsFile& operator=(const CgnsFile&) = delete;
  int fn() const { return fn_; }
  // Throws naming the file, the node and libcgns's message if a call failed.
  void check(int rc, const std::string& where) const {
    if (rc != CG_OK) detail::io_fail(path_ + ": " + where + ": " + cg_get_error());
  }
  void close() {
    const int fn = fn_;
    fn_ = -1;
    check(cg_close(fn), "close");
  }

 private:
  const std::string& path_;
  int fn_ = -1;
};

struct TriSection {
  cgsize_t start, end;  // CGNS element ids
  size_t first;         // index of its first triangle in MeshData::tris
  std::string name;
};

// Our own files keep the tag values in a Descriptor_t "tetmesh_tag" under each TETRA_4
// section and BC_t, so that a round trip keeps them; other files number by order.
constexpr const char* kTagDescriptor = "tetmesh_tag";

bool read_tag_descriptor(int32_t* tag) {
  int n = 0;
  if (cg_ndescriptors(&n) != CG_OK) return false;
  for (int d = 1; d <= n; ++d) {
    char name[64] = {};
    char* text = nullptr;
    if (cg_descriptor_read(d, name, &text) != CG_OK) return false;
    const std::string value = text ? text : "";
    if (text) cg_free(text);
    if (std::string(name) != kTagDescriptor) continue;
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || v < INT32_MIN || v > INT32_MAX) return false;
    *tag = static_cast<int32_t>(v);
    return true;
  }
  return false;
}

void write_tag_descriptor(const CgnsFile& f, int32_t tag, const std::string& where) {
  f.check(cg_descriptor_write(kTagDescriptor, std::to_string(tag).c_str()), where);
}

MeshData read_cgns_locked(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    detail::io_fail("cannot read '" + path + "': not a regular file");
  }
  // libcgns allocates nothing for us: every array size comes from the file's metadata and
  // must fit in the file (uncompressed storage), so a forged size cannot exhaust memory.
  const uint64_t file_size = static_cast<uint64_t>(st.st_size);
  auto bound = [&](uint64_t count, uint64_t bytes_each, const std::string& what) {
    if (count > static_cast<uint64_t>(INT32_MAX) || count * bytes_each > file_size) {
      detail::io_fail(path + ": " + what + ": " + std::to_string(count) +
                      " items do not fit in the file's " + std::to_string(file_size) + " bytes");
    }
  };

  CgnsFile f(path, CG_MODE_READ);
  const int fn = f.fn();
  int nbases = 0;
  f.check(cg_nbases(fn, &nbases), "cg_nbases");
  if (nbases < 1) detail::io_fail(path + ": no CGNSBase_t node");
  char name[64] = {};
  int cell_dim = 0, phys_dim = 0;
  f.check(cg_base_read(fn, 1, name, &cell_dim, &phys_dim), "base 1");
  const std::string base = "base '" + std::string(name) + "'";
  if (cell_dim != 3) {
    detail::io_fail(path + ": " + base + ": cell dimension " + std::to_string(cell_dim) +
                    " (only 3)");
  }
  int nzones = 0;
  f.check(cg_nzones(fn, 1, &nzones), base);
  int zone = 0;
  for (int z = 1; z <= nzones && zone == 0; ++z) {
    CGNS_ENUMT(ZoneType_t) type;
    f.check(cg_zone_type(fn, 1, z, &type), base + " zone " + std::to_string(z));
    if (type == CGNS_ENUMV(Unstructured)) zone = z;
  }
  if (zone == 0) detail::io_fail(path + ": " + base + ": no unstructured zone");
  cgsize_t size[3] = {0, 0, 0};
  f.check(cg_zone_read(fn, 1, zone, name, size), base + " zone " + std::to_string(zone));
  const std::string where = base + " zone '" + std::string(name) + "'";
  if (size[0] < 1) detail::io_fail(path + ": " + where + ": no vertices");
  const uint64_t nv = static_cast<uint64_t>(size[0]);
  bound(nv, 24, where + ": vertices");

  MeshData m;
  m.xyz.resize(nv * 3);
  {
    std::vector<double> c(nv);
    const char* const names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int k = 0; k < 3; ++k) {
      cgsize_t lo = 1, hi = size[0];
      f.check(cg_coord_read(fn, 1, zone, names[k], CGNS_ENUMV(RealDouble), &lo, &hi, c.data()),
              where + ": " + names[k]);
      for (size_t i = 0; i < nv; ++i) {
        if (!std::isfinite(c[i])) {
          detail::io_fail(path + ": " + where + ": " + names[k] + " of vertex " +
                          std::to_string(i + 1) + " is not finite");
        }
        m.xyz[3 * i + k] = c[i];
      }
    }
  }

  int nsections = 0;
  f.check(cg_nsections(fn, 1, zone, &nsections), where);
  std::vector<TriSection> tri_sections;
  int32_t region = 0;
  std::vector<cgsize_t> conn;
  for (int s = 1; s <= nsections; ++s) {
    CGNS_ENUMT(ElementType_t) type;
    cgsize_t start = 0, end = 0;
    int nbndry = 0, parent_flag = 0;
    f.check(cg_section_read(fn, 1, zone, s, name, &type, &start, &end, &nbndry, &parent_flag),
            where + " section " + std::to_string(s));
    const std::string sec = where + " section '" + std::string(name) + "'";
    const bool tet = type == CGNS_ENUMV(TETRA_4), tri = type == CGNS_ENUMV(TRI_3);
    if (!tet && !tri) {
      const bool volume = type == CGNS_ENUMV(HEXA_8) || type == CGNS_ENUMV(PENTA_6) ||
                          type == CGNS_ENUMV(PYRA_5) || type == CGNS_ENUMV(TETRA_10) ||
                          type == CGNS_ENUMV(MIXED) || type == CGNS_ENUMV(NFACE_n);
      if (volume) {
        detail::io_fail(path + ": " + sec + ": element type " +
                        std::string(cg_ElementTypeName(type)) +
                        ": only TETRA_4 volume sections are supported");
      }
      continue;  // BAR_2, QUAD_4, NODE...: nothing we keep
    }
    if (end < start || start < 1) {
      detail::io_fail(path + ": " + sec + ": bad element range " + std::to_string(start) + ".." +
                      std::to_string(end));
    }
    const int per = tet ? 4 : 3;
    const uint64_t count = static_cast<uint64_t>(int64_t{end} - int64_t{start}) + 1;
    bound(count, static_cast<uint64_t>(per) * sizeof(cgsize_t) / 2, sec);
    cgsize_t data_size = 0;
    f.check(cg_ElementDataSize(fn, 1, zone, s, &data_size), sec);
    if (static_cast<uint64_t>(data_size) != count * per) {
      detail::io_fail(path + ": " + sec + ": " + std::to_string(data_size) + " node ids for " +
                      std::to_string(count) + " elements");
    }
    conn.resize(count * per);
    f.check(cg_elements_read(fn, 1, zone, s, conn.data(), nullptr), sec);
    std::vector<int32_t>& ids = tet ? m.tets : m.tris;
    const size_t first = ids.size() / per;
    for (size_t i = 0; i < conn.size(); ++i) {
      if (conn[i] < 1 || static_cast<uint64_t>(conn[i]) > nv) {
        detail::io_fail(path + ": " + sec + ": element " + std::to_string(start + i / per) +
                        ": node " + std::to_string(conn[i]) + " out of range [1, " +
                        std::to_string(nv) + "]");
      }
      ids.push_back(static_cast<int32_t>(conn[i] - 1));
    }
    if (tet) {
      ++region;
      int32_t value = region;
      if (cg_goto(fn, 1, "Zone_t", zone, "Elements_t", s, "end") == CG_OK) {
        read_tag_descriptor(&value);
      }
      m.tet_refs.resize(m.tets.size() / 4, value);
      m.region_names[value] = name;
    } else {
      tri_sections.push_back({start, end, first, name});
    }
  }
  if (m.tets.empty()) detail::io_fail(path + ": " + where + ": no TETRA_4 section");
  m.tri_tags.assign(m.tris.size() / 3, 0);

  int nbocos = 0;
  f.check(cg_nbocos(fn, 1, zone, &nbocos), where);
  if (nbocos == 0) {
    for (size_t k = 0; k < tri_sections.size(); ++k) {
      const int32_t tag = static_cast<int32_t>(k + 1);
      const TriSection& t = tri_sections[k];
      std::fill(m.tri_tags.begin() + t.first,
                m.tri_tags.begin() + t.first + static_cast<size_t>(t.end - t.start + 1), tag);
      m.tag_names[tag] = t.name;
    }
  }
  for (int bc = 1; bc <= nbocos; ++bc) {
    CGNS_ENUMT(BCType_t) bctype;
    CGNS_ENUMT(PointSetType_t) ptset;
    CGNS_ENUMT(DataType_t) normal_type;
    cgsize_t npnts = 0, normal_size = 0;
    int normal_index[3] = {0, 0, 0}, ndataset = 0;
    f.check(cg_boco_info(fn, 1, zone, bc, name, &bctype, &ptset, &npnts, normal_index, &normal_size,
                         &normal_type, &ndataset),
            where + " BC " + std::to_string(bc));
    const std::string bcw = where + " BC '" + std::string(name) + "'";
    CGNS_ENUMT(GridLocation_t) location;
    f.check(cg_boco_gridlocation_read(fn, 1, zone, bc, &location), bcw);
    const bool range = ptset == CGNS_ENUMV(PointRange) || ptset == CGNS_ENUMV(ElementRange);
    const bool list = ptset == CGNS_ENUMV(PointList) || ptset == CGNS_ENUMV(ElementList);
    if (!range && !list) detail::io_fail(path + ": " + bcw + ": unsupported point set type");
    if (npnts < 0 || (range && npnts != 2)) {
      detail::io_fail(path + ": " + bcw + ": " + std::to_string(npnts) + " points");
    }
    bound(static_cast<uint64_t>(npnts), sizeof(cgsize_t) / 2, bcw);
    std::vector<cgsize_t> pnts(static_cast<size_t>(npnts));
    // Normals are not read (NormalList null).
    f.check(cg_boco_read(fn, 1, zone, bc, pnts.data(), nullptr), bcw);
    int32_t tag = bc;
    if (cg_goto(fn, 1, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end") == CG_OK) {
      read_tag_descriptor(&tag);
    }
    m.tag_names[tag] = name;
    if (location == CGNS_ENUMV(Vertex)) {
      std::unordered_set<int64_t> nodes;
      if (range) {
        // 64-bit loop: the range ends may be anything, including the type's maximum.
        const int64_t lo = std::max<int64_t>(pnts[0], 1), hi = std::min<int64_t>(pnts[1], size[0]);
        for (int64_t v = lo; v <= hi; ++v) nodes.insert(v - 1);
      } else {
        for (const cgsize_t v : pnts) nodes.insert(v - 1);
      }
      for (size_t t = 0; t < m.tri_tags.size(); ++t) {
        if (nodes.count(m.tris[3 * t]) && nodes.count(m.tris[3 * t + 1]) &&
            nodes.count(m.tris[3 * t + 2])) {
          m.tri_tags[t] = tag;
        }
      }
      continue;
    }
    auto tag_element = [&](cgsize_t id) {
      for (const TriSection& t : tri_sections) {
        if (id >= t.start && id <= t.end) {
          m.tri_tags[t.first + static_cast<size_t>(id - t.start)] = tag;
          return;
        }
      }
    };
    if (range) {
      const int64_t lo = pnts[0], hi = pnts[1];
      for (const TriSection& t : tri_sections) {
        const int64_t first = std::max<int64_t>(lo, t.start), last = std::min<int64_t>(hi, t.end);
        for (int64_t id = first; id <= last; ++id) tag_element(static_cast<cgsize_t>(id));
      }
    } else {
      for (const cgsize_t id : pnts) tag_element(id);
    }
  }
  return m;
}

void write_cgns_locked(const std::string& path, const MeshData& mesh) {
  detail::check_writable(path, mesh);
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  if (nv + nt + nf > static_cast<size_t>(INT32_MAX)) {
    throw Error(Status::kInvalidArgument,
                "cannot write '" + path + "': more than 2^31-1 vertices and elements");
  }
  CgnsFile f(path, CG_MODE_WRITE);
  const int fn = f.fn();
  int base = 0, zone = 0, index = 0;
  f.check(cg_base_write(fn, "Base", 3, 3, &base), "base");
  cgsize_t size[3] = {static_cast<cgsize_t>(nv), static_cast<cgsize_t>(nt), 0};
  f.check(cg_zone_write(fn, base, "Zone", size, CGNS_ENUMV(Unstructured), &zone), "zone");
  {
    std::vector<double> c(nv);
    const char* const names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int k = 0; k < 3; ++k) {
      for (size_t i = 0; i < nv; ++i) c[i] = mesh.xyz[3 * i + k];
      f.check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), names[k], c.data(), &index),
              names[k]);
    }
  }
  // Section and BC names: at most 32 characters, unique.
  auto node_name = [](const std::map<int32_t, std::string>& names, int32_t tag,
                      const char* fallback) {
    const auto it = names.find(tag);
    std::string s =
        it != names.end() && !it->second.empty() ? it->second : fallback + std::to_string(tag);
    for (char& c : s) {
      if (c == '/') c = '_';
    }
    return s.substr(0, 32);
  };
  std::map<int32_t, std::vector<size_t>> by_region, by_tag;
  for (size_t i = 0; i < nt; ++i)
    by_region[mesh.tet_refs.empty() ? 0 : mesh.tet_refs[i]].push_back(i);
  for (size_t i = 0; i < nf; ++i) by_tag[mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i]].push_back(i);
  std::map<std::string, int> used;
  auto unique = [&](std::string s) {
    while (used.count(s)) s = s.substr(0, 28) + "_" + std::to_string(used.size());
    used[s] = 1;
    return s;
  };
  cgsize_t next = 1;
  std::vector<cgsize_t> conn;
  for (const auto& [region, tets] : by_region) {
    conn.clear();
    for (const size_t i : tets) {
      for (int k = 0; k < 4; ++k) conn.push_back(mesh.tets[4 * i + k] + 1);
    }
    const cgsize_t end = next + static_cast<cgsize_t>(tets.size()) - 1;
    const std::string sec = unique(node_name(mesh.region_names, region, "region_"));
    f.check(cg_section_write(fn, base, zone, sec.c_str(), CGNS_ENUMV(TETRA_4), next, end, 0,
                             conn.data(), &index),
            "section " + sec);
    f.check(cg_goto(fn, base, "Zone_t", zone, "Elements_t", index, "end"), "section " + sec);
    write_tag_descriptor(f, region, "section " + sec);
    next = end + 1;
  }
  for (const auto& [tag, tris] : by_tag) {
    conn.clear();
    for (const size_t i : tris) {
      for (int k = 0; k < 3; ++k) conn.push_back(mesh.tris[3 * i + k] + 1);
    }
    const cgsize_t range[2] = {next, next + static_cast<cgsize_t>(tris.size()) - 1};
    const std::string name = unique(node_name(mesh.tag_names, tag, "tag_"));
    f.check(cg_section_write(fn, base, zone, name.c_str(), CGNS_ENUMV(TRI_3), range[0], range[1], 0,
                             conn.data(), &index),
            "section " + name);
    int bc = 0;
    f.check(cg_boco_write(fn, base, zone, name.c_str(), CGNS_ENUMV(BCTypeUserDefined),
                          CGNS_ENUMV(PointRange), 2, range, &bc),
            "BC " + name);
    f.check(cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(FaceCenter)), "BC " + name);
    f.check(cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end"), "BC " + name);
    write_tag_descriptor(f, tag, "BC " + name);
    next = range[1] + 1;
  }
  f.close();
}

}  // namespace

bool cgns_supported() { return true; }

MeshData read_cgns(const std::string& path) {
  return detail::out_of_memory_as_error(path, [&] {
    std::lock_guard<std::mutex> lock(cgns_mutex());
    return read_cgns_locked(path);
  });
}

void write_cgns(const std::string& path, const MeshData& mesh) {
  detail::out_of_memory_as_error(path, [&] {
    std::lock_guard<std::mutex> lock(cgns_mutex());
    write_cgns_locked(path, mesh);
  });
}

#else  // !TETMESH_HAVE_CGNS

bool cgns_supported() { return false; }

MeshData read_cgns(const std::string& path) {
  throw Error(Status::kUnsupported,
              "cannot read '" + path + "': this library was built without CGNS (libcgns)");
}

void write_cgns(const std::string& path, const MeshData&) {
  throw Error(Status::kUnsupported,
              "cannot write '" + path + "': this library was built without CGNS (libcgns)");
}

#endif

}  // namespace tetmesh::io
