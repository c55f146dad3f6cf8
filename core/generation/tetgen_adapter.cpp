// The TetGen adapter. See tetgen_adapter.hpp for the contract.
#include "generation/tetgen_adapter.hpp"

#include <cxxabi.h>
#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "mesh/mesh_faces.hpp"
#include "surface/surface_check.hpp"

// Library mode: TetGen throws int instead of calling exit() (Debian's libtet is built so).
// The header is clean under -Wall -Wextra -Wpedantic with GCC 12 and Clang 14.
#define TETLIBRARY
#include <tetgen.h>

#if defined(__SANITIZE_ADDRESS__)
#define TETMESH_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TETMESH_LSAN 1
#endif
#endif
#ifdef TETMESH_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace tetmesh::generation {
namespace {

[[noreturn]] void invalid(const std::string& what) {
  fail(Status::kInvalidArgument, "tetgen: " + what);
}

// ---------------------------------------------------------------------------------------
// Switches and input validation.

// Letters TetGen accepts that keep the output in memory, silent and of the shape we read.
// Rejected, e.g.: g/k (write files), V/C/h (print), f/o2/N/E/F/B (change the output arrays),
// d (detect only, no mesh), w/m/i/R (need inputs we do not pass), J (unused nodes kept).
constexpr const char* kAllowedLetters = "pYrqaAODTMScneIzQ";

std::string make_switches(const std::string& user, char mode) {
  const char forbidden_mode = mode == 'p' ? 'r' : 'p';
  for (size_t i = 0; i < user.size(); ++i) {
    const char c = user[i];
    if ((c >= '0' && c <= '9') || c == '.' || c == '/') continue;
    if (c == forbidden_mode || std::strchr(kAllowedLetters, c) == nullptr) {
      invalid("switch '" + std::string(1, c) + "' is not supported here (switches \"" + user +
              "\")");
    }
    // A bare "a" means per-region/per-tet volume lists, which we never pass.
    const char next = i + 1 < user.size() ? user[i + 1] : '\0';
    if (c == 'a' && !((next >= '0' && next <= '9') || next == '.')) {
      invalid("switch 'a' needs a maximum volume, e.g. a0.01 (switches \"" + user + "\")");
    }
  }
  std::string s = user;
  if (s.find(mode) == std::string::npos) s.insert(s.begin(), mode);
  return s + "Qz";
}

void copy_points(const std::vector<double>& xyz, tetgenio& in) {
  in.pointlist = new REAL[xyz.size()];
  std::copy(xyz.begin(), xyz.end(), in.pointlist);
  in.numberofpoints = static_cast<int>(xyz.size() / 3);
}

// ---------------------------------------------------------------------------------------
// Running TetGen.
//
// TetGen 1.5.0 cannot fail safely: terminatetetgen() frees the mesh's memory pools and then
// throws an int, and unwinding that exception runs ~tetgenmesh(), which frees them again (a
// use-after-free, crashing or corrupting the heap; AddressSanitizer shows it on every
// failing input). So TetGen's exception must never be unwound:
//  - TetGen runs on a thread of its own, whose stack holds no catch handler. A C++ exception
//    that finds no handler makes the runtime call std::terminate *before* unwinding anything.
//  - For the duration of the run our terminate handler is installed. On the TetGen thread it
//    takes the thrown code, releases the exception and longjmp()s back to the thread's entry,
//    skipping TetGen's frames (and their broken destructors); elsewhere it defers to the
//    previous handler.
// Costs of a failed run: TetGen's own function-local buffers leak (5 to 60 KB on the
// self-intersecting surfaces tried) and TetGen may have printed a line on stdout. An assert() in
// TetGen would still abort the process: that is what the input validation is for.
// (A fork()ed child would contain all of this, but forking a multithreaded caller can
// deadlock on allocator locks, as it did under AddressSanitizer, and TSan forbids it.)

// Serializes TetGen runs: TetGen's exact predicates keep their error bounds and static filters
// in globals, reset by every run from its own bounding box, and the terminate handler is
// process-wide.
std::mutex& tetgen_mutex() {
  static std::mutex m;
  return m;
}

struct TetgenJob {
  char* switches;
  tetgenio* in;
  tetgenio* out;
  std::jmp_buf escape;
  enum Outcome { kNotRun, kDone, kThrewInt, kNoMemory, kUnknownException } outcome = kNotRun;
  int code = 0;  // TetGen's thrown code, for kThrewInt
};

thread_local TetgenJob* t_job = nullptr;  // set only on the TetGen thread
std::atomic<std::terminate_handler> g_previous_terminate{nullptr};

[[noreturn]] void tetgen_terminate() {
  TetgenJob* job = t_job;
  if (job == nullptr) {  // a genuine terminate on another thread
    if (std::terminate_handler previous = g_previous_terminate.load()) previous();
    std::abort();
  }
  {
    const std::exception_ptr current = std::current_exception();
    try {
      std::rethrow_exception(current);
    } catch (int code) {
      job->outcome = TetgenJob::kThrewInt;
      job->code = code;
    } catch (const std::bad_alloc&) {
      job->outcome = TetgenJob::kNoMemory;
    } catch (...) {
      job->outcome = TetgenJob::kUnknownException;
    }
  }
  // The runtime "caught" the exception before calling us; end that catch to free it.
  abi::__cxa_end_catch();
  std::longjmp(job->escape, 1);
}

// The TetGen thread. No try/catch here or anywhere above, on purpose (see the top).
void* tetgen_thread(void* arg) {
  TetgenJob* job = static_cast<TetgenJob*>(arg);
#ifdef TETMESH_LSAN
  __lsan_disable();  // what a failed run leaks is TetGen's (see the top)
#endif
  t_job = job;
  if (setjmp(job->escape) == 0) {
    tetrahedralize(job->switches, job->in, job->out);
    job->outcome = TetgenJob::kDone;
  }
  t_job = nullptr;
#ifdef TETMESH_LSAN
  __lsan_enable();
#endif
  return nullptr;
}

// Runs TetGen; its failures become Error.
void run_tetgen(const std::string& switches, tetgenio& in, tetgenio& out) {
  std::vector<char> argv(switches.begin(), switches.end());  // TetGen wants a char*
  argv.push_back('\0');
  TetgenJob job;
  job.switches = argv.data();
  job.in = &in;
  job.out = &out;

  const std::string where = "tetgen \"" + switches + "\" failed: ";
  {
    std::lock_guard<std::mutex> lock(tetgen_mutex());
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    // Not the platform default, which is small in places; TetGen recurses in some steps.
    pthread_attr_setstacksize(&attr, size_t{64} << 20);
    g_previous_terminate.store(std::set_terminate(tetgen_terminate));
    pthread_t thread;
    const int rc = pthread_create(&thread, &attr, tetgen_thread, &job);
    if (rc == 0) pthread_join(thread, nullptr);
    std::set_terminate(g_previous_terminate.load());
    pthread_attr_destroy(&attr);
    if (rc != 0) fail(Status::kOutOfMemory, where + "cannot start a thread: " + std::strerror(rc));
  }
  switch (job.outcome) {
    case TetgenJob::kDone:
      return;
    case TetgenJob::kNoMemory:
      fail(Status::kOutOfMemory, where + "out of memory");
    case TetgenJob::kUnknownException:
    case TetgenJob::kNotRun:
      fail(Status::kInternal, where + "unexpected exception");
    case TetgenJob::kThrewInt:
      break;
  }
  switch (job.code) {  // the codes of TetGen's terminatetetgen()
    case 1:
      fail(Status::kOutOfMemory, where + "out of memory");
    case 3:
      fail(Status::kInvalidArgument, where + "the surface intersects itself");
    case 4:
      fail(Status::kInvalidArgument, where + "an input feature is below the tolerance (switch T)");
    case 5:
      fail(Status::kInvalidArgument, where + "two input facets are too close");
    case 10:
      fail(Status::kInvalidArgument, where + "invalid input");
    default:
      fail(Status::kInternal, where + "internal error, code " + std::to_string(job.code));
  }
}

// ---------------------------------------------------------------------------------------
// Output.

struct FaceHash {
  size_t operator()(const FaceKey& f) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int32_t v : f) h = (h ^ static_cast<uint32_t>(v)) * 0x100000001b3ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// Turns TetGen's output into MeshData: positive tets, boundary triangles oriented out of
// the tet on their side (for a face between two regions: the side with the smaller ref).
io::MeshData convert_output(const tetgenio& out, const std::string& switches) {
  const std::string where = "tetgen \"" + switches + "\": ";
  if (out.numberofcorners != 4) fail(Status::kInternal, where + "output tets are not linear");
  if (out.numberoftetrahedra <= 0 || out.tetrahedronlist == nullptr) {
    // What TetGen does with a surface that does not enclose a volume.
    fail(Status::kInvalidArgument, where + "no tetrahedra in the output (is the surface closed?)");
  }
  if (out.numberofpoints <= 0 || out.pointlist == nullptr) {
    fail(Status::kInternal, where + "no nodes in the output");
  }
  io::MeshData mesh;
  const size_t nn = static_cast<size_t>(out.numberofpoints);
  const size_t nt = static_cast<size_t>(out.numberoftetrahedra);
  const size_t nf = out.trifacelist != nullptr ? static_cast<size_t>(out.numberoftrifaces) : 0;
  mesh.xyz.assign(out.pointlist, out.pointlist + 3 * nn);
  mesh.tets.assign(out.tetrahedronlist, out.tetrahedronlist + 4 * nt);
  mesh.tris.assign(out.trifacelist, out.trifacelist + 3 * nf);
  for (int32_t v : mesh.tets) {
    if (v < 0 || static_cast<size_t>(v) >= nn) fail(Status::kInternal, where + "bad tet node");
  }
  for (int32_t v : mesh.tris) {
    if (v < 0 || static_cast<size_t>(v) >= nn) fail(Status::kInternal, where + "bad face node");
  }
  mesh.tet_refs.assign(nt, 0);
  if (out.numberoftetrahedronattributes > 0 && out.tetrahedronattributelist != nullptr) {
    const size_t na = static_cast<size_t>(out.numberoftetrahedronattributes);
    for (size_t t = 0; t < nt; ++t) {
      mesh.tet_refs[t] = static_cast<int32_t>(std::lround(out.tetrahedronattributelist[t * na]));
    }
  }
  mesh.tri_tags.assign(nf, 0);
  if (out.trifacemarkerlist != nullptr) {
    mesh.tri_tags.assign(out.trifacemarkerlist, out.trifacemarkerlist + nf);
  }

  // TetGen's orientation convention is not ours in every version: decide it by the sign of
  // the total volume (robust against a single near-flat tet), then flip all tets alike.
  const double* x = mesh.xyz.data();
  double total = 0.0;
  for (size_t t = 0; t < nt; ++t) {
    const int32_t* v = &mesh.tets[4 * t];
    total += orient3d(x + 3 * v[0], x + 3 * v[1], x + 3 * v[2], x + 3 * v[3]);
  }
  if (total < 0.0) {
    for (size_t t = 0; t < nt; ++t) std::swap(mesh.tets[4 * t + 2], mesh.tets[4 * t + 3]);
  }

  // Orient each boundary triangle out of an incident tet: for a positive (v0,v1,v2,v3) the
  // outward faces are (v1,v2,v3), (v0,v3,v2), (v0,v1,v3), (v0,v2,v1), opposite v0..v3.
  std::unordered_map<FaceKey, size_t, FaceHash> tri_of_face;
  tri_of_face.reserve(2 * nf);
  for (size_t f = 0; f < nf; ++f) {
    tri_of_face.emplace(sorted_face(mesh.tris[3 * f], mesh.tris[3 * f + 1], mesh.tris[3 * f + 2]),
                        f);
  }
  std::vector<size_t> owner(nf, SIZE_MAX);
  for (size_t t = 0; t < nt && nf > 0; ++t) {
    const int32_t* v = &mesh.tets[4 * t];
    for (const auto& face : kLocalFaceNodes) {
      const int32_t a = v[face[0]], b = v[face[1]], c = v[face[2]];
      const auto it = tri_of_face.find(sorted_face(a, b, c));
      if (it == tri_of_face.end()) continue;
      const size_t tri = it->second;
      if (owner[tri] != SIZE_MAX && mesh.tet_refs[owner[tri]] <= mesh.tet_refs[t]) continue;
      owner[tri] = t;
      mesh.tris[3 * tri] = a;
      mesh.tris[3 * tri + 1] = b;
      mesh.tris[3 * tri + 2] = c;
    }
  }
  return mesh;
}

}  // namespace

io::MeshData tetgen_tetrahedralize(const io::SurfaceData& surface, const std::string& switches) {
  const std::string sw = make_switches(switches, 'p');
  // TetGen asserts, overflows or crashes on surfaces that are not closed, flat, degenerate,
  // huge or self-intersecting: it never sees one. Interfaces between regions (edges of more
  // than two triangles) are fine for TetGen, so the multi-region form is accepted.
  surface::CheckOptions checks;
  checks.manifold = false;
  try {
    surface::check_surface(surface, checks);
  } catch (const Error& e) {
    fail(e.status(), std::string("tetgen: ") + e.what());
  }
  const size_t ntri = surface.tris.size() / 3;

  tetgenio in, out;
  in.firstnumber = 0;
  copy_points(surface.xyz, in);
  // One facet per triangle, so that Y keeps exactly the input triangles. Each facet is
  // initialized before the count is set so that ~tetgenio frees correctly after bad_alloc.
  in.facetlist = new tetgenio::facet[ntri];
  for (size_t f = 0; f < ntri; ++f) tetgenio::init(&in.facetlist[f]);
  in.numberoffacets = static_cast<int>(ntri);
  in.facetmarkerlist = new int[ntri];
  for (size_t f = 0; f < ntri; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.numberofpolygons = 1;
    tetgenio::polygon& poly = facet.polygonlist[0];
    poly.vertexlist = new int[3];
    poly.numberofvertices = 3;
    std::copy(&surface.tris[3 * f], &surface.tris[3 * f] + 3, poly.vertexlist);
    in.facetmarkerlist[f] = surface.tri_tags.empty() ? 0 : surface.tri_tags[f];
  }
  run_tetgen(sw, in, out);
  return convert_output(out, sw);
}

}  // namespace tetmesh::generation
