// Gmsh .msh reader: versions 2.2 and 4.1, ASCII and binary (either byte order). Sections
// other than MeshFormat, PhysicalNames, Entities, Nodes and Elements are skipped. Messages
// name the file and the line (ASCII) or the byte offset (binary data).
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "io/binary_stream.hpp"
#include "io/gmsh_types.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

using detail::BinaryStream;
using detail::quote;
using detail::TextReader;

// Node tags to 0-based indices: a dense table when the tags are compact, else a hash map.
class NodeIndex {
 public:
  void build(const std::vector<int64_t>& tags) {
    int64_t max_tag = 0;
    for (const int64_t t : tags) max_tag = t > max_tag ? t : max_tag;
    dense_ = max_tag <= 2 * static_cast<int64_t>(tags.size()) + 1024;
    if (dense_) {
      table_.assign(static_cast<size_t>(max_tag) + 1, -1);
    } else {
      map_.reserve(tags.size());
    }
    for (size_t i = 0; i < tags.size(); ++i) {
      const int32_t index = static_cast<int32_t>(i);
      const bool fresh =
          dense_ ? table_[static_cast<size_t>(tags[i])] < 0 : map_.emplace(tags[i], index).second;
      if (!fresh) {
        duplicate_ = tags[i];
        return;
      }
      if (dense_) table_[static_cast<size_t>(tags[i])] = index;
    }
  }
  int64_t duplicate() const { return duplicate_; }
  // -1 if the tag is not a node.
  int32_t find(int64_t tag) const {
    if (tag < 0) return -1;
    if (dense_)
      return tag < static_cast<int64_t>(table_.size()) ? table_[static_cast<size_t>(tag)] : -1;
    const auto it = map_.find(tag);
    return it == map_.end() ? -1 : it->second;
  }

 private:
  bool dense_ = true;
  std::vector<int32_t> table_;
  std::unordered_map<int64_t, int32_t> map_;
  int64_t duplicate_ = -1;
};

class MshReader {
 public:
  MshReader(const std::string& path, std::string_view bytes)
      : path_(path), bytes_(bytes), r_(path, bytes, false) {}

  MeshData read() {
    std::string_view tok = r_.token();
    if (tok != "$MeshFormat") {
      r_.fail("expected $MeshFormat, got " + quote(tok) + " (not a Gmsh .msh file?)");
    }
    read_format();
    while (!(tok = r_.token()).empty()) {
      if (tok.size() < 2 || tok[0] != '$') r_.fail("expected a $Section, got " + quote(tok));
      const std::string name(tok.substr(1));
      if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Entities" && version_ == 41) {
        read_entities();
      } else if (name == "Nodes") {
        once(seen_nodes_, "$Nodes");
        version_ == 41 ? read_nodes4() : read_nodes2();
        index_.build(node_tags_);
        if (index_.duplicate() >= 0) {
          r_.fail("$Nodes: node tag " + std::to_string(index_.duplicate()) + " appears twice");
        }
        continue;  // the readers consumed $EndNodes
      } else if (name == "Elements") {
        if (!seen_nodes_) r_.fail("$Elements before $Nodes");
        once(seen_elements_, "$Elements");
        version_ == 41 ? read_elements4() : read_elements2();
        continue;
      } else {
        skip_section(name);
        continue;
      }
      expect_end(name);
    }
    if (!seen_nodes_) detail::io_fail(path_ + ": no $Nodes section");
    if (m_.tets.empty()) {
      detail::io_fail(path_ + ": no tetrahedra (element type 4): not a volume mesh");
    }
    for (const auto& [key, name] : names_) {
      if (key.first == 2) m_.tag_names[key.second] = name;
      if (key.first == 3) m_.region_names[key.second] = name;
    }
    return std::move(m_);
  }

 private:
  void once(bool& seen, const char* what) {
    if (seen) r_.fail(std::string("duplicate ") + what + " section");
    seen = true;
  }

  void expect_end(const std::string& name) {
    const std::string_view tok = r_.token();
    if (tok != "$End" + name) {
      if (binary_) {
        detail::io_fail(path_ + ": byte " + std::to_string(r_.offset()) + ": expected $End" + name +
                        ", got " + quote(tok));
      }
      r_.fail("expected $End" + name + ", got " + quote(tok));
    }
  }

  void skip_section(const std::string& name) {
    const std::string end = "$End" + name;
    const size_t at = bytes_.find(end, r_.offset());
    if (at == std::string_view::npos) r_.fail("$" + name + ": no " + end + " (file truncated?)");
    // Count the lines we jump over while the file is still text.
    while (!binary_ && r_.offset() < at) {
      r_.skip_past_newline();
    }
    r_.seek(at + end.size());
  }

  void read_format() {
    const std::string_view v = r_.token();
    if (v == "4.1") {
      version_ = 41;
    } else if (v == "2.2" || v == "2" || v == "2.0" || v == "2.1") {
      version_ = 22;
    } else {
      r_.fail("$MeshFormat: version " + quote(v) + " not supported (2.2 or 4.1)");
    }
    const int64_t file_type = r_.read_int("$MeshFormat: file type");
    const int64_t data_size = r_.read_int("$MeshFormat: data size");
    if (file_type != 0 && file_type != 1) {
      r_.fail("$MeshFormat: file type " + std::to_string(file_type) + " (0 ASCII, 1 binary)");
    }
    binary_ = file_type == 1;
    if (binary_) {
      if (data_size != 8) {
        r_.fail("$MeshFormat: data size " + std::to_string(data_size) + " not supported (8)");
      }
      r_.skip_past_newline();
      BinaryStream b(path_, bytes_, false, r_.offset());
      const int32_t one = b.i32("$MeshFormat: byte order mark");
      if (one != 1 && one != 0x01000000) {
        b.fail("$MeshFormat: byte order mark is " + std::to_string(one) + ", expected 1");
      }
      big_endian_ = one != 1 ? !detail::host_is_big_endian() : detail::host_is_big_endian();
      r_.seek(b.pos());
    }
    expect_end("MeshFormat");
  }

  BinaryStream binary_at_next_line() {
    r_.skip_past_newline();
    return BinaryStream(path_, bytes_, big_endian_, r_.offset());
  }

  void read_physical_names() {
    const int32_t n = r_.check_count(r_.read_int("$PhysicalNames"), 3, "$PhysicalNames");
    for (int32_t i = 0; i < n; ++i) {
      const int64_t dim = r_.read_int("$PhysicalNames: dimension");
      const int32_t tag = r_.read_int32("$PhysicalNames: tag");
      std::string_view rest = r_.rest_of_line();
      const size_t open = rest.find('"'), close = rest.rfind('"');
      if (open == std::string_view::npos || close == open) {
        r_.fail("$PhysicalNames: name of group " + std::to_string(tag) + " is not quoted");
      }
      names_[{dim, tag}] = std::string(rest.substr(open + 1, close - open - 1));
    }
  }

  // ---- version 2.2 ----

  void read_nodes2() {
    const int64_t count = r_.read_int("$Nodes: count");
    if (binary_) {
      BinaryStream b = binary_at_next_line();
      if (count < 0 || count > INT32_MAX) b.fail("$Nodes: count " + std::to_string(count));
      b.need(static_cast<uint64_t>(count) * 28, "$Nodes");
      reserve_nodes(count);
      for (int64_t i = 0; i < count; ++i) {
        node_tags_.push_back(b.i32("$Nodes: node tag"));
        for (int k = 0; k < 3; ++k) m_.xyz.push_back(b.f64("$Nodes: coordinate"));
      }
      r_.seek(b.pos());
    } else {
      reserve_nodes(r_.check_count(count, 4, "$Nodes"));
      for (int64_t i = 0; i < count; ++i) {
        node_tags_.push_back(r_.read_int("$Nodes: node tag"));
        for (int k = 0; k < 3; ++k) m_.xyz.push_back(r_.read_double_on_line("$Nodes: coordinate"));
        r_.skip_line();
      }
    }
    check_node_tags();
    expect_end("Nodes");
  }

  void read_elements2() {
    const int64_t count = r_.read_int("$Elements: count");
    if (binary_) {
      BinaryStream b = binary_at_next_line();
      if (count < 0 || count > INT32_MAX) b.fail("$Elements: count " + std::to_string(count));
      int64_t done = 0;
      std::vector<int64_t> nodes;
      while (done < count) {
        const int32_t type = b.i32("$Elements: element type");
        const int32_t in_block = b.i32("$Elements: elements following");
        const int32_t ntags = b.i32("$Elements: number of tags");
        const GmshType t = gmsh_type(type);
        if (t.nodes == 0) b.fail("$Elements: unknown element type " + std::to_string(type));
        if (in_block < 1 || in_block > count - done || ntags < 0 || ntags > 64) {
          b.fail("$Elements: bad block header (" + std::to_string(in_block) + " elements, " +
                 std::to_string(ntags) + " tags)");
        }
        b.need(static_cast<uint64_t>(in_block) * 4 * (1 + ntags + t.nodes), "$Elements");
        nodes.resize(static_cast<size_t>(t.nodes));
        for (int32_t e = 0; e < in_block; ++e) {
          const size_t at = b.pos();
          b.i32("$Elements: element tag");
          int32_t physical = 0;
          for (int32_t k = 0; k < ntags; ++k) {
            const int32_t v = b.i32("$Elements: tag");
            if (k == 0) physical = v;
          }
          for (int64_t& v : nodes) v = b.i32("$Elements: node");
          add_element(t, type, physical, nodes,
                      [&](const std::string& msg) { b.fail_at(at, msg); });
        }
        done += in_block;
      }
      r_.seek(b.pos());
    } else {
      r_.check_count(count, 4, "$Elements");
      std::vector<int64_t> nodes;
      for (int64_t e = 0; e < count; ++e) {
        r_.read_int("$Elements: element tag");
        const int64_t type = r_.read_int_on_line("$Elements: element type");
        const int64_t ntags = r_.read_int_on_line("$Elements: number of tags");
        if (ntags < 0 || ntags > 64) r_.fail("$Elements: " + std::to_string(ntags) + " tags");
        int32_t physical = 0;
        for (int64_t k = 0; k < ntags; ++k) {
          const int64_t v = r_.read_int_on_line("$Elements: tag");
          if (k == 0) physical = static_cast<int32_t>(v);
        }
        const GmshType t = gmsh_type(type);
        if (t.nodes == 0) r_.fail("$Elements: unknown element type " + std::to_string(type));
        nodes.resize(static_cast<size_t>(t.nodes));
        for (int64_t& v : nodes) v = r_.read_int_on_line("$Elements: node");
        add_element(t, type, physical, nodes, [&](const std::string& msg) { r_.fail(msg); });
        r_.skip_line();
      }
    }
    expect_end("Elements");
  }

  // ---- version 4.1 ----

  // Reads an unsigned count: size_t in binary, a number in ASCII.
  int64_t count4(BinaryStream* b, const char* what) { return b ? b->u64(what) : r_.read_int(what); }
  int64_t int4(BinaryStream* b, const char* what) { return b ? b->i32(what) : r_.read_int(what); }
  double real4(BinaryStream* b, const char* what) {
    return b ? b->f64(what) : r_.read_double(what);
  }
  [[noreturn]] void fail4(BinaryStream* b, const std::string& msg) {
    if (b) b->fail(msg);
    r_.fail(msg);
  }
  // A count of items of at least `bytes` binary bytes or `numbers` ASCII numbers each.
  void check4(BinaryStream* b, int64_t count, uint64_t bytes, int numbers, const char* what) {
    if (count < 0 || count > INT32_MAX) {
      fail4(b, std::string(what) + ": count " + std::to_string(count) + " out of range");
    }
    if (b) {
      b->need(static_cast<uint64_t>(count) * bytes, what);
    } else {
      r_.check_count(count, numbers, what);
    }
  }

  void read_entities() {
    BinaryStream stream = binary_at_next_line_if_binary();
    BinaryStream* b = binary_ ? &stream : nullptr;
    int64_t counts[4];
    for (int64_t& c : counts) c = count4(b, "$Entities: count");
    for (int dim = 0; dim < 4; ++dim) {
      check4(b, counts[dim], dim == 0 ? 36 : 68, dim == 0 ? 5 : 9, "$Entities");
      for (int64_t i = 0; i < counts[dim]; ++i) {
        const int64_t tag = int4(b, "$Entities: entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) real4(b, "$Entities: bounding box");
        const int64_t nphys = count4(b, "$Entities: number of physical tags");
        check4(b, nphys, 4, 1, "$Entities: physical tags");
        for (int64_t k = 0; k < nphys; ++k) {
          const int64_t phys = int4(b, "$Entities: physical tag");
          if (k == 0) physical_[{dim, tag}] = static_cast<int32_t>(phys);
        }
        if (dim > 0) {
          const int64_t nbound = count4(b, "$Entities: number of bounding entities");
          check4(b, nbound, 4, 1, "$Entities: bounding entities");
          for (int64_t k = 0; k < nbound; ++k) int4(b, "$Entities: bounding entity");
        }
      }
    }
    if (b) r_.seek(b->pos());
  }

  BinaryStream binary_at_next_line_if_binary() {
    if (binary_) return binary_at_next_line();
    return BinaryStream(path_, bytes_, big_endian_, r_.offset());
  }

  void read_nodes4() {
    BinaryStream stream = binary_at_next_line_if_binary();
    BinaryStream* b = binary_ ? &stream : nullptr;
    const int64_t blocks = count4(b, "$Nodes: number of blocks");
    const int64_t total = count4(b, "$Nodes: number of nodes");
    count4(b, "$Nodes: min node tag");
    count4(b, "$Nodes: max node tag");
    check4(b, blocks, 20, 4, "$Nodes: blocks");
    check4(b, total, 32, 4, "$Nodes");
    reserve_nodes(total);
    for (int64_t block = 0; block < blocks; ++block) {
      const int64_t dim = int4(b, "$Nodes: entity dimension");
      int4(b, "$Nodes: entity tag");
      const int64_t parametric = int4(b, "$Nodes: parametric");
      const int64_t n = count4(b, "$Nodes: nodes in block");
      if (dim < 0 || dim > 3 || (parametric != 0 && parametric != 1)) {
        fail4(b, "$Nodes: bad block header (dimension " + std::to_string(dim) + ", parametric " +
                     std::to_string(parametric) + ")");
      }
      if (n < 0 || n > total - static_cast<int64_t>(node_tags_.size())) {
        fail4(b, "$Nodes: block of " + std::to_string(n) + " nodes exceeds the total " +
                     std::to_string(total));
      }
      const int extra = parametric ? static_cast<int>(dim) : 0;
      check4(b, n, 32 + 8 * extra, 4 + extra, "$Nodes: block");
      for (int64_t i = 0; i < n; ++i) node_tags_.push_back(count4(b, "$Nodes: node tag"));
      for (int64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) m_.xyz.push_back(real4(b, "$Nodes: coordinate"));
        for (int k = 0; k < extra; ++k) real4(b, "$Nodes: parametric coordinate");
      }
    }
    if (static_cast<int64_t>(node_tags_.size()) != total) {
      fail4(b, "$Nodes: blocks hold " + std::to_string(node_tags_.size()) + " nodes, header says " +
                   std::to_string(total));
    }
    if (b) r_.seek(b->pos());
    check_node_tags();
    expect_end("Nodes");
  }

  void read_elements4() {
    BinaryStream stream = binary_at_next_line_if_binary();
    BinaryStream* b = binary_ ? &stream : nullptr;
    const int64_t blocks = count4(b, "$Elements: number of blocks");
    const int64_t total = count4(b, "$Elements: number of elements");
    count4(b, "$Elements: min element tag");
    count4(b, "$Elements: max element tag");
    check4(b, blocks, 20, 4, "$Elements: blocks");
    check4(b, total, 16, 2, "$Elements");
    std::vector<int64_t> nodes;
    for (int64_t block = 0; block < blocks; ++block) {
      const int64_t dim = int4(b, "$Elements: entity dimension");
      const int64_t entity = int4(b, "$Elements: entity tag");
      const int64_t type = int4(b, "$Elements: element type");
      const int64_t n = count4(b, "$Elements: elements in block");
      const GmshType t = gmsh_type(type);
      if (t.nodes == 0) fail4(b, "$Elements: unknown element type " + std::to_string(type));
      check4(b, n, 8 * (1 + static_cast<uint64_t>(t.nodes)), 1 + t.nodes, "$Elements: block");
      const auto phys = physical_.find({dim, entity});
      const int32_t physical = phys == physical_.end() ? 0 : phys->second;
      nodes.resize(static_cast<size_t>(t.nodes));
      for (int64_t e = 0; e < n; ++e) {
        const size_t at = b ? b->pos() : 0;
        count4(b, "$Elements: element tag");
        for (int64_t& v : nodes) v = count4(b, "$Elements: node");
        add_element(t, type, physical, nodes, [&](const std::string& msg) {
          if (b) b->fail_at(at, msg);
          r_.fail(msg);
        });
      }
    }
    if (b) r_.seek(b->pos());
    expect_end("Elements");
  }

  // ---- shared ----

  void reserve_nodes(int64_t count) {
    node_tags_.reserve(node_tags_.size() + static_cast<size_t>(count));
    m_.xyz.reserve(m_.xyz.size() + 3 * static_cast<size_t>(count));
  }

  void check_node_tags() {
    if (node_tags_.size() > static_cast<size_t>(INT32_MAX)) r_.fail("$Nodes: too many nodes");
    for (const int64_t t : node_tags_) {
      if (t < 1) r_.fail("$Nodes: node tag " + std::to_string(t) + " (tags start at 1)");
    }
  }

  template <typename Fail>
  void add_element(const GmshType& t, int64_t type, int32_t physical,
                   const std::vector<int64_t>& nodes, Fail&& fail) {
    std::vector<int32_t>* ids = nullptr;
    if (type == kGmshTetrahedron) {
      ids = &m_.tets;
      m_.tet_refs.push_back(physical);
    } else if (type == kGmshTriangle) {
      ids = &m_.tris;
      m_.tri_tags.push_back(physical);
    } else if (t.dim == 3) {
      fail("element type " + std::to_string(type) + " (" + t.name +
           ") is not a linear tetrahedron: only tetrahedral meshes are supported");
    } else {
      return;  // points, lines, quads and high-order surface elements: not ours to keep
    }
    for (const int64_t tag : nodes) {
      const int32_t index = index_.find(tag);
      if (index < 0) fail("element node " + std::to_string(tag) + " is not in $Nodes");
      ids->push_back(index);
    }
  }

  const std::string& path_;
  std::string_view bytes_;
  TextReader r_;
  MeshData m_;
  int version_ = 0;
  bool binary_ = false;
  bool big_endian_ = false;
  bool seen_nodes_ = false, seen_elements_ = false;
  std::vector<int64_t> node_tags_;
  NodeIndex index_;
  std::map<std::pair<int64_t, int64_t>, std::string> names_;  // (dim, tag) -> name
  std::map<std::pair<int64_t, int64_t>, int32_t> physical_;   // (dim, entity) -> physical
};

}  // namespace

MeshData detail::parse_gmsh(const std::string& path, std::string_view bytes) {
  return out_of_memory_as_error(path, [&] { return MshReader(path, bytes).read(); });
}

MeshData read_gmsh(const std::string& path) {
  return detail::out_of_memory_as_error(
      path, [&] { return detail::parse_gmsh(path, detail::read_file(path)); });
}

}  // namespace tetmesh::io
