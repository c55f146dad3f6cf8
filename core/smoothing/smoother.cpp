#include "smoothing/smoother.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <utility>

#include "common/geometry.hpp"
#include "common/reserve_headroom.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/kernels.hpp"  // cost_inline: the trials' cost without a call
#include "quality/quality.hpp"

namespace tetmesh {

namespace {

// Nodes of one colour per thread below which a colour runs on fewer threads. The last
// colours of a sweep are small; at 64 the ones of 64-127 nodes ran serially (150k sphere, 2
// threads: smoothing 0.362 s against 0.367 s, 6 alternating pairs; 24 and 64 only tried).
constexpr size_t kNodesPerThread = 24;
// Nodes handed to a thread at a time: most nodes of a colour are skipped at once, the rest
// take a long search, and in fixed halves one thread often waited for the other.
constexpr size_t kNodesPerGrain = 8;

// accepted_ of a node not tried because its star is good (skip_below).
constexpr uint8_t kSkipped = 2;

// The point of the convex hull of `g` nearest the origin (Gilbert's algorithm). For a
// max of smooth functions its negative is the steepest common descent direction of all
// the nearly-worst tets, where the worst tet's own gradient would just trade one bad tet
// for another.
Vec3 min_norm_point(const std::vector<Vec3>& g) {
  Vec3 x = g[0];
  for (int iter = 0; iter < 32; ++iter) {
    size_t best = 0;
    double lowest = dot(g[0], x);
    for (size_t i = 1; i < g.size(); ++i) {
      const double d = dot(g[i], x);
      if (d < lowest) {
        lowest = d;
        best = i;
      }
    }
    const Vec3 diff = x - g[best];
    const double dd = dot(diff, diff);
    // Relative to the gradients' size, like the second test: a mesh scaled by a power of two
    // makes the same decisions (an absolute 1e-30 stopped at once near 1e150).
    if (dd <= 1e-30 * dot(g[0], g[0]) || dot(x, x) - lowest <= 1e-12 * dot(x, x)) break;
    const double lambda = std::clamp(dot(x, diff) / dd, 0.0, 1.0);
    const Vec3 next = x - lambda * diff;
    // An iteration is a function of x alone: once it returns x bit for bit, every later one
    // would too, so the remaining iterations cannot change the result.
    if (std::memcmp(&next, &x, sizeof x) == 0) break;
    x = next;
  }
  return x;
}

}  // namespace

Smoother::Smoother(TetMesh& mesh, TetCosts& costs, const SmoothingOptions& options)
    : mesh_(mesh),
      costs_(costs),
      options_(options),
      four_costs_(quality::four_costs_avx2()),
      four_gradients_(quality::four_gradients_avx2()) {
  if (options_.threads > 1 && !options_.seed_mode)
    pool_ = std::make_unique<WorkerPool>(options_.threads);
}

Smoother::~Smoother() = default;

void Smoother::reset(const SmoothingOptions& options) {
  options_ = options;
  stats_ = {};
  moved_.clear();
  // A pool of another size is remade; one not needed now is kept for a later reset (pool()
  // does not lend it meanwhile, and the runs use options_.threads threads at most).
  if (options_.threads > 1 && !options_.seed_mode && (!pool_ || pool_->size() != options_.threads))
    pool_ = std::make_unique<WorkerPool>(options_.threads);
  // The arrays are kept: room for the mesh as it is, without resize()'s doubling.
  const size_t nodes = static_cast<size_t>(mesh_.node_count());
  const size_t slots = static_cast<size_t>(mesh_.tet_slot_count());
  reserve_with_headroom(marked_, nodes);
  reserve_with_headroom(settled_, nodes);
  reserve_with_headroom(node_index_, nodes);
  reserve_with_headroom(touched_mark_, slots);
  reserve_with_headroom(visited_, slots);
}

bool Smoother::run(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets,
                   const std::function<bool()>& cancel) {
  // De-duplicate with a mark array: `nodes` can be long and repetitive, sorting it was a
  // visible share of the run time. marked_ stays set during the sweeps: 1 = marked and its
  // star changed since it was last tried, 2 = marked and nothing to retry.
  marked_.resize(mesh_.node_count(), 0);
  moved_.clear();
  const bool remember = options_.remember_settled && !options_.seed_mode;
  if (remember) settled_.resize(mesh_.node_count(), 0);
  std::vector<int32_t> marked;
  marked.reserve(nodes.size());
  for (int32_t v : nodes)
    if (v >= 0 && v < mesh_.node_count() && !marked_[v] && mesh_.node_movable(v) &&
        mesh_.node_tet(v) >= 0) {
      // A settled node stays in the colouring (so the order of the others does not change)
      // but is tried only once its star changes.
      marked_[v] = remember && settled_[v] ? 2 : 1;
      stats_.skipped_settled += marked_[v] == 2;
      marked.push_back(v);
    }
  std::sort(marked.begin(), marked.end());  // a fixed visiting order: deterministic output
  // Smoothing never changes connectivity: walk each star once, not once per sweep.
  scratch_.resize(static_cast<size_t>(std::max(1, options_.threads)));
  if (!options_.seed_mode) walk_stars(marked);
  if (!options_.seed_mode) colour_nodes(marked);
  // Each tet is reported once per run: with ~25 tets a star and many moves, the list would
  // otherwise be the largest allocation of a run on a big mesh.
  touched_mark_.resize(mesh_.tet_slot_count(), 0);
  const size_t touched_begin = touched_tets.size();
  bool completed = true;
  for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
    if (cancel && cancel()) {
      completed = false;
      break;
    }
    if (options_.seed_mode) {
      seed_sweep(marked, touched_tets);
      continue;
    }
    // Guarded moves are deterministic, so a node whose star did not change since its last
    // rejected try would be rejected again: only retry nodes next to a node that moved.
    // Colour by colour: the nodes of one colour share no tet, so they move independently
    // (in parallel), and the bookkeeping after each colour runs in a fixed order.
    int64_t moved = 0;
    for (size_t c = 0; c + 1 < class_offsets_.size(); ++c) {
      work_.clear();
      // Each item's room in new_touched_: its star's size (the tets it may report).
      new_touched_offsets_.assign(1, 0);
      for (int32_t k = class_offsets_[c]; k < class_offsets_[c + 1]; ++k) {
        const int32_t i = class_items_[k];
        if (marked_[marked[i]] != 1) continue;
        marked_[marked[i]] = 2;
        work_.push_back(i);
        new_touched_offsets_.push_back(new_touched_offsets_.back() + star_offsets_[i + 1] -
                                       star_offsets_[i]);
      }
      accepted_.assign(work_.size(), 0);
      new_touched_counts_.resize(work_.size());
      if (new_touched_.size() < static_cast<size_t>(new_touched_offsets_.back()))
        new_touched_.resize(static_cast<size_t>(new_touched_offsets_.back()));
      const double floor =
          options_.distribution ? options_.distribution_skip_below : options_.skip_below;
      const bool skip_good = floor >= 0;
      const bool inline_cost = costs_.cost_fn == &quality::cost;
      auto move_range = [&](size_t begin, size_t end, int worker) {
        Scratch& scratch = scratch_[static_cast<size_t>(worker)];
        for (size_t w = begin; w < end; ++w) {
          const int32_t i = work_[w];
          const int32_t* star = star_tets_.data() + star_offsets_[i];
          const int count = star_offsets_[i + 1] - star_offsets_[i];
          // The star's worst cost, for the floor and for move_guarded (which needs it too).
          double worst = -1;
          if (skip_good || !options_.distribution)
            for (int j = 0; j < count; ++j) worst = std::max(worst, costs_.cost[star[j]]);
          if (skip_good && worst <= floor) {
            accepted_[w] = kSkipped;
            continue;
          }
          const int32_t v = marked[i];
          if (options_.distribution)
            accepted_[w] = inline_cost ? move_distribution<true>(v, star, count, scratch)
                                       : move_distribution<false>(v, star, count, scratch);
          else
            accepted_[w] = inline_cost ? move_guarded<true>(v, star, count, worst, scratch)
                                       : move_guarded<false>(v, star, count, worst, scratch);
          if (accepted_[w]) {
            mark_star_changed(star, count, remember);
            // The star's tets not yet reported this run, in star order. The stars of one
            // colour are disjoint, so no other thread reads or writes these tets' marks, and
            // which tets are new does not depend on the other items of the colour: the list
            // appended below in item order is the one a serial loop would make.
            int32_t* out = new_touched_.data() + new_touched_offsets_[w];
            int32_t fresh = 0;
            for (int j = 0; j < count; ++j)
              if (!touched_mark_[star[j]]) {
                touched_mark_[star[j]] = 1;
                out[fresh++] = star[j];
              }
            new_touched_counts_[w] = fresh;
          }
        }
      };
      // Below some tens of nodes a thread costs more than it saves.
      const int threads = static_cast<int>(
          std::min(scratch_.size(), std::max<size_t>(1, work_.size() / kNodesPerThread)));
      if (threads <= 1 || !pool_)
        move_range(0, work_.size(), 0);
      else
        pool_->run_shared(work_.size(), threads, kNodesPerGrain, move_range);
      for (size_t w = 0; w < work_.size(); ++w) {
        if (accepted_[w] == kSkipped) {
          marked_[marked[work_[w]]] = 3;  // not tried, so not settled either
          ++stats_.skipped_good;
          continue;
        }
        ++stats_.attempts;
        if (!accepted_[w]) continue;
        ++moved;
        ++stats_.moves;
        moved_.push_back(marked[work_[w]]);
        if (options_.distribution) ++stats_.distribution_moves;
        const int32_t* fresh = new_touched_.data() + new_touched_offsets_[w];
        touched_tets.insert(touched_tets.end(), fresh, fresh + new_touched_counts_[w]);
      }
    }
    if (moved == 0) break;
  }
  // A node still at 2 was rejected at its present star: the next run need not try it.
  for (int32_t v : marked) {
    if (remember) settled_[v] = marked_[v] == 2;
    marked_[v] = 0;
  }
  for (size_t k = touched_begin; k < touched_tets.size(); ++k) touched_mark_[touched_tets[k]] = 0;
  // The stars (4 entries a tet when every node is smoothed) are not kept for the flips that
  // run between smoothing runs: they were part of the optimizer's memory peak.
  std::vector<int32_t>().swap(star_tets_);
  std::vector<int32_t>().swap(star_offsets_);
  std::vector<int32_t>().swap(new_touched_);
  return completed;
}

void Smoother::invalidate(const std::vector<int32_t>& nodes) {
  for (int32_t v : nodes)
    if (v >= 0 && static_cast<size_t>(v) < settled_.size()) settled_[v] = 0;
}

void Smoother::walk_stars(const std::vector<int32_t>& marked) {
  star_offsets_.assign(1, 0);
  star_tets_.clear();
  const size_t count = marked.size();
  const int threads =
      static_cast<int>(std::min(scratch_.size(), std::max<size_t>(1, count / kNodesPerThread)));
  if (count * 8 > static_cast<size_t>(mesh_.node_count())) {
    // Stars of many nodes (the distribution stage takes every node): their exact sizes,
    // counted over the tets, give each star its place, so the walks can run in parallel
    // and the array is allocated once (grown by doubling, its spare capacity was up to 16
    // bytes a tet of the mesh).
    star_size_.assign(mesh_.node_count(), 0);
    for (int32_t t = 0; t < mesh_.tet_slot_count(); ++t)
      if (mesh_.tet_alive(t))
        for (int k = 0; k < 4; ++k) {
          const int32_t u = mesh_.tet(t)[k];
          if (marked_[u]) ++star_size_[u];
        }
    star_offsets_.resize(count + 1);
    for (size_t i = 0; i < count; ++i)
      star_offsets_[i + 1] = star_offsets_[i] + star_size_[marked[i]];
    std::vector<int32_t>().swap(star_size_);
    const size_t total = static_cast<size_t>(star_offsets_[count]);
    if (threads > 1 && pool_) {
      star_tets_.resize(total);
      std::atomic<bool> mismatch{false};
      pool_->run(count, threads, [&](size_t begin, size_t end, int worker) {
        Scratch& scratch = scratch_[static_cast<size_t>(worker)];
        // Worker 0 is the caller: the serial walks' scratch, kept between runs.
        std::vector<uint8_t>& visited = worker == 0 ? visited_ : scratch.visited;
        for (size_t i = begin; i < end; ++i) {
          mesh_.tets_around_node(marked[i], scratch.star, visited);
          if (static_cast<int32_t>(scratch.star.size()) !=
              star_offsets_[i + 1] - star_offsets_[i]) {
            mismatch.store(true, std::memory_order_relaxed);
            return;
          }
          std::copy(scratch.star.begin(), scratch.star.end(),
                    star_tets_.begin() + star_offsets_[i]);
        }
      });
      for (size_t k = 1; k < scratch_.size(); ++k) std::vector<uint8_t>().swap(scratch_[k].visited);
      if (!mismatch.load()) return;
      // A star the face walk does not reach whole (not seen on a valid mesh): walk serially.
      star_tets_.clear();
    } else {
      star_tets_.reserve(total);  // one thread: the serial walk below, allocated once
    }
    star_offsets_.assign(1, 0);
  }
  for (int32_t v : marked) {
    mesh_.tets_around_node(v, star_, visited_);
    star_tets_.insert(star_tets_.end(), star_.begin(), star_.end());
    star_offsets_.push_back(static_cast<int32_t>(star_tets_.size()));
  }
}

void Smoother::mark_star_changed(const int32_t* star, int count, bool remember) {
  // Runs inside a colour's parallel loop. Two nodes of a colour can share a neighbour, so
  // two threads may store to one flag: the stores are atomic, and since they all store the
  // same value (a marked node becomes "to retry", a settled flag is cleared) and nothing
  // reads these flags until the colour ends, the outcome does not depend on the threads.
  // Without branches (whether a star node is marked follows no pattern): a marked node's
  // flag becomes 1 (the moved node's too, it is marked), an unmarked one's stays 0 and its
  // settled flag is cleared. A marked node's settled flag keeps its value: no thread writes
  // it, run() sets it from marked_ at the end.
  // The flag arrays' bases and each tet's four nodes are read once into locals: a byte store
  // may alias anything, so the compiler otherwise reloaded them after every flag written.
  uint8_t* const marked_flags = marked_.data();
  uint8_t* const settled_flags = settled_.data();
  for (int j = 0; j < count; ++j) {
    const int32_t* row = mesh_.tet(star[j]);
    const int32_t n[4] = {row[0], row[1], row[2], row[3]};
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
      uint8_t* mark = marked_flags + n[k];
      const uint8_t marked = __atomic_load_n(mark, __ATOMIC_RELAXED) != 0;
      __atomic_store_n(mark, marked, __ATOMIC_RELAXED);
      if (remember) {
        uint8_t* settled = settled_flags + n[k];
        const uint8_t keep = __atomic_load_n(settled, __ATOMIC_RELAXED) & (0 - marked);
        __atomic_store_n(settled, keep, __ATOMIC_RELAXED);
      }
    }
  }
}

void Smoother::colour_nodes(const std::vector<int32_t>& marked) {
  // Greedy colouring in the (sorted) marked order: the smallest colour no marked node of the
  // star has. Deterministic, and about as many colours as the largest star.
  std::vector<int32_t> colour(marked.size(), -1), used;
  // Marked node -> its index; -1 between runs, so a run sets and clears only its own nodes.
  std::vector<int32_t>& index_of = node_index_;
  if (index_of.size() < static_cast<size_t>(mesh_.node_count()))
    index_of.resize(static_cast<size_t>(mesh_.node_count()), -1);
  for (size_t i = 0; i < marked.size(); ++i) index_of[marked[i]] = static_cast<int32_t>(i);
  const size_t count = marked.size();
  const int threads =
      static_cast<int>(std::min(scratch_.size(), std::max<size_t>(1, count / kNodesPerThread)));
  int32_t colours = 0;
  // Node i takes the smallest colour not set in `used` (its coloured neighbours' colours).
  auto take_free_colour = [&](size_t i) {
    int32_t c = 0;
    while (used[c]) ++c;
    colour[i] = c;
    colours = std::max(colours, c + 1);
  };
  // The colour of node i, from the marked nodes u < i (the only ones coloured yet) of its star.
  auto colour_from = [&](size_t i, const int32_t* earlier, const int32_t* earlier_end) {
    used.assign(colours + 1, 0);
    for (const int32_t* u = earlier; u != earlier_end; ++u) used[colour[*u]] = 1;
    take_free_colour(i);
  };
  if (threads > 1 && pool_) {
    // The stars' reads (four node ids a tet, and their indices) were most of the colouring:
    // each thread lists, for its contiguous part of the nodes, the earlier marked nodes of each
    // star; the greedy pass then reads those short lists in order. The same colours: a node's
    // colour depends on the set of its earlier neighbours' colours only.
    std::vector<size_t> part_begin(scratch_.size(), count), part_end(scratch_.size(), count);
    std::vector<int32_t> list_end(count);  // per node: the end of its list in its part's list
    pool_->run(count, threads, [&](size_t begin, size_t end, int worker) {
      Scratch& scratch = scratch_[static_cast<size_t>(worker)];
      std::vector<int32_t>& out = scratch.earlier_neighbours;
      // Once each (the lists are a few times shorter): seen[u] is the last node listing u.
      std::vector<int32_t>& seen = scratch.seen_by;
      seen.assign(count, -1);
      part_begin[static_cast<size_t>(worker)] = begin;
      part_end[static_cast<size_t>(worker)] = end;
      out.clear();
      for (size_t i = begin; i < end; ++i) {
        const int32_t self = static_cast<int32_t>(i);
        for (int32_t j = star_offsets_[i]; j < star_offsets_[i + 1]; ++j) {
          const int32_t* n = mesh_.tet(star_tets_[j]);
          for (int k = 0; k < 4; ++k) {
            const int32_t u = index_of[n[k]];
            if (u < 0 || u >= self || seen[u] == self) continue;
            seen[u] = self;
            out.push_back(u);
          }
        }
        list_end[i] = static_cast<int32_t>(out.size());
      }
    });
    // The parts in the order of their nodes: the greedy pass needs every earlier node coloured.
    std::vector<size_t> parts(scratch_.size());
    for (size_t k = 0; k < parts.size(); ++k) parts[k] = k;
    std::sort(parts.begin(), parts.end(),
              [&](size_t a, size_t b) { return part_begin[a] < part_begin[b]; });
    for (size_t k : parts) {
      if (part_begin[k] >= count) continue;  // this thread had no part
      const std::vector<int32_t>& lists = scratch_[k].earlier_neighbours;
      int32_t first = 0;
      for (size_t i = part_begin[k]; i < part_end[k]; ++i) {
        colour_from(i, lists.data() + first, lists.data() + list_end[i]);
        first = list_end[i];
      }
    }
    for (Scratch& scratch : scratch_) {
      std::vector<int32_t>().swap(scratch.earlier_neighbours);
      std::vector<int32_t>().swap(scratch.seen_by);
    }
  } else {
    for (size_t i = 0; i < count; ++i) {
      used.assign(colours + 1, 0);
      for (int32_t j = star_offsets_[i]; j < star_offsets_[i + 1]; ++j)
        for (int k = 0; k < 4; ++k) {
          const int32_t u = index_of[mesh_.tet(star_tets_[j])[k]];
          if (u >= 0 && colour[u] >= 0) used[colour[u]] = 1;
        }
      take_free_colour(i);
    }
  }
  class_offsets_.assign(colours + 1, 0);
  for (int32_t c : colour) ++class_offsets_[c + 1];
  for (int32_t c = 0; c < colours; ++c) class_offsets_[c + 1] += class_offsets_[c];
  class_items_.resize(marked.size());
  std::vector<int32_t> fill(class_offsets_.begin(), class_offsets_.end() - 1);
  for (size_t i = 0; i < marked.size(); ++i)
    class_items_[fill[colour[i]]++] = static_cast<int32_t>(i);
  for (int32_t v : marked) index_of[v] = -1;
}

void Smoother::add_touched(const int32_t* tets, int count, std::vector<int32_t>& touched_tets) {
  for (int k = 0; k < count; ++k)
    if (!touched_mark_[tets[k]]) {
      touched_mark_[tets[k]] = 1;
      touched_tets.push_back(tets[k]);
    }
}

template <bool kInlineCost>
[[gnu::always_inline]] inline double Smoother::trial_cost(int32_t t) const {
  if constexpr (kInlineCost) {
    const TetMesh& mesh = mesh_;
    const int32_t* n = mesh.tet(t);
    return quality::detail::cost_inline(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]),
                                        mesh.node(n[3]));
  } else {
    return costs_.compute(mesh_, t);
  }
}

void Smoother::fill_trial_points(const int32_t* star, const int* order, int count,
                                 Scratch& scratch) const {
  const TetMesh& mesh = mesh_;
  const int padded = (count + 3) / 4 * 4;
  scratch.trial_points.resize(static_cast<size_t>(4 * padded));
  const double** out = scratch.trial_points.data();
  for (int j = 0; j < count; ++j, out += 4) {
    const int32_t* n = mesh.tet(star[order ? order[j] : j]);
    out[0] = mesh.node(n[0]);
    out[1] = mesh.node(n[1]);
    out[2] = mesh.node(n[2]);
    out[3] = mesh.node(n[3]);
  }
  for (int j = count; j < padded; ++j, out += 4) std::copy(out - 4, out, out);  // the last tet
}

template <bool kInlineCost>
bool Smoother::move_guarded(int32_t v, const int32_t* star, int count, double local_max,
                            Scratch& scratch) {
  if (!(local_max > 0)) return false;
  // The trials below read every star tet's nodes, one tet at a time behind a cost call: most
  // of the smoother's own time was waiting for those rows. Asked for here, they load together.
  for (int j = 0; j < count; ++j) __builtin_prefetch(mesh_.tet(star[j]));
  double min_inradius = INFINITY;
  // Gradients (with respect to v) of the tets within a small band of the worst cost.
  const double band = local_max - 0.02 * local_max;
  std::vector<Vec3>& gradients = scratch.gradients;
  gradients.clear();
  double grad[12];
  // The nearly-worst tets first in the trials below: a rejected trial is usually rejected by
  // one of them, so it ends after a tet or two instead of half the star. The verdict is the
  // same in any order.
  std::vector<int>& order = scratch.order;
  order.resize(static_cast<size_t>(count));
  int ordered = 0;
  for (int j = 0; j < count; ++j)
    if (costs_.cost[star[j]] >= band) order[ordered++] = j;
  const int nearly_worst = ordered;
  for (int k = 0; k < count; ++k)
    if (!(costs_.cost[star[k]] >= band)) order[ordered++] = k;
  const bool wide = wide_trials(kInlineCost);
  if (wide) fill_trial_points(star, order.data(), count, scratch);
  // The step scale: the seed takes the smallest inradius of the whole star; the nearly worst
  // tets are the ones being moved for, and this is a tenth of the run time cheaper.
  auto take_gradient = [&](double inradius, const double* gradient) {
    min_inradius = std::min(min_inradius, inradius);
    gradients.push_back({gradient[0], gradient[1], gradient[2]});
  };
  if (wide) {
    // Four at a time in order (the lanes past the nearly-worst tets are wasted).
    for (int i = 0; i < nearly_worst; i += 4) {
      int nodes[4];
      for (int l = 0; l < 4; ++l)
        nodes[l] = local_index(mesh_.tet(star[order[std::min(i + l, count - 1)]]), v);
      double costs[4], inradii[4];
      four_gradients_(scratch.trial_points.data() + 4 * i, nodes, costs, grad, inradii);
      for (int l = 0; l < std::min(4, nearly_worst - i); ++l)
        take_gradient(inradii[l], grad + 3 * l);
    }
  } else {
    for (int i = 0; i < nearly_worst; ++i) {
      const int32_t* n = mesh_.tet(star[order[i]]);
      double inradius;
      quality::cost_gradient_at(std::as_const(mesh_).node(n[0]), std::as_const(mesh_).node(n[1]),
                                std::as_const(mesh_).node(n[2]), std::as_const(mesh_).node(n[3]),
                                local_index(n, v), grad, inradius);
      take_gradient(inradius, grad);
    }
  }
  // Gradients scale as 1 / length: far from unit size (coordinates near 1e150 or 1e-120) their
  // squares would underflow or overflow, so bring them back by a power of two (exact).
  // The step below, beta * min_inradius * g / |g|, depends only on g's direction, so g stays
  // scaled.
  scale_to_safe(gradients.data(), static_cast<int>(gradients.size()));
  Vec3 g = min_norm_point(gradients);
  double length = norm(g);
  if (!(length > 1e-14 * norm(gradients[0]))) {
    // The worst tets pull in opposite directions: fall back to the very worst one.
    g = gradients[0];
    length = norm(g);
  }
  if (!(length > 0) || !std::isfinite(length) || !(min_inradius > 0)) return false;
  double step = options_.beta * min_inradius / length;
  double* x = mesh_.node(v);
  const double old[3] = {x[0], x[1], x[2]};
  scratch.trial_costs.resize(count);
  for (int attempt = 0; attempt <= options_.halvings; ++attempt, step *= 0.5) {
    x[0] = old[0] - step * g.x;
    x[1] = old[1] - step * g.y;
    x[2] = old[2] - step * g.z;
    bool better = true;
    if (wide) {
      // Four tets at a time in the same order: the verdict is whether every cost is below
      // local_max, and an accepted trial has computed them all, as the loop below.
      for (int i = 0; i < count && better; i += 4) {
        double c[4];
        four_costs_(scratch.trial_points.data() + 4 * i, c);
        for (int l = 0; l < std::min(4, count - i); ++l) {
          scratch.trial_costs[order[i + l]] = c[l];
          better = better && c[l] < local_max;
        }
      }
    } else {
      for (int i = 0; i < count && better; ++i) {
        const int k = order[i];
        scratch.trial_costs[k] = trial_cost<kInlineCost>(star[k]);
        better = scratch.trial_costs[k] < local_max;
      }
    }
    if (!better) continue;
    for (int k = 0; k < count; ++k) costs_.cost[star[k]] = scratch.trial_costs[k];
    return true;
  }
  x[0] = old[0];
  x[1] = old[1];
  x[2] = old[2];
  return false;
}

template <bool kInlineCost>
bool Smoother::move_distribution(int32_t v, const int32_t* star, int count, Scratch& scratch) {
  // Descent on the star's sum of cost^p: the steepest direction of the whole star, not of
  // its worst tets, so the middle of the distribution improves once the max is settled.
  // p = 2, the default, without pow: the same values (pow is correctly rounded), cheaper.
  const bool square = options_.power == 2;
  auto power_of = [&](double c) { return square ? c * c : std::pow(c, options_.power); };
  double local_max = -1, local_sum = 0;
  for (int j = 0; j < count; ++j) {
    __builtin_prefetch(mesh_.tet(star[j]));  // read by the gradients below (as in move_guarded)
    const double c = costs_.cost[star[j]];
    local_max = std::max(local_max, c);
    local_sum += power_of(c);
  }
  if (!(local_max > 0) || !(local_max < 1)) return false;
  const double ceiling = std::max(local_max, options_.distribution_cap);
  std::vector<Vec3>& gradients = scratch.gradients;
  gradients.clear();
  double min_inradius = INFINITY;
  double grad[12];
  auto take_gradient = [&](double c, double inradius, const double* gradient) {
    min_inradius = std::min(min_inradius, inradius);
    const double w = square ? 2 * std::max(c, 0.0)
                            : options_.power * std::pow(std::max(c, 0.0), options_.power - 1);
    gradients.push_back({w * gradient[0], w * gradient[1], w * gradient[2]});
  };
  const bool wide = wide_trials(kInlineCost);
  if (wide) {
    // The trials' points serve the gradients too: four tets at a time, in star order.
    fill_trial_points(star, nullptr, count, scratch);
    for (int i = 0; i < count; i += 4) {
      int nodes[4];
      for (int l = 0; l < 4; ++l)
        nodes[l] = local_index(mesh_.tet(star[std::min(i + l, count - 1)]), v);
      double costs[4], inradii[4];
      four_gradients_(scratch.trial_points.data() + 4 * i, nodes, costs, grad, inradii);
      for (int l = 0; l < std::min(4, count - i); ++l)
        take_gradient(costs[l], inradii[l], grad + 3 * l);
    }
  } else {
    for (int j = 0; j < count; ++j) {
      const int32_t* n = mesh_.tet(star[j]);
      double inradius;
      const double c = quality::cost_gradient_at(
          std::as_const(mesh_).node(n[0]), std::as_const(mesh_).node(n[1]),
          std::as_const(mesh_).node(n[2]), std::as_const(mesh_).node(n[3]), local_index(n, v), grad,
          inradius);
      take_gradient(c, inradius, grad);
    }
  }
  scale_to_safe(gradients.data(), static_cast<int>(gradients.size()));
  Vec3 g{0, 0, 0};
  for (const Vec3& d : gradients) g = g + d;
  const double length = norm(g);
  if (!(length > 0) || !std::isfinite(length) || !(min_inradius > 0)) return false;
  double step = options_.beta * min_inradius / length;
  double* x = mesh_.node(v);
  const double old[3] = {x[0], x[1], x[2]};
  scratch.trial_costs.resize(count);
  for (int attempt = 0; attempt <= options_.halvings; ++attempt, step *= 0.5) {
    x[0] = old[0] - step * g.x;
    x[1] = old[1] - step * g.y;
    x[2] = old[2] - step * g.z;
    const double target = local_sum * (1 - options_.distribution_gain);
    bool within = true;
    double sum = 0;
    // The terms are >= 0, so a partial sum at the target already decides: stop there.
    // One body for both paths, so the sum is accumulated in the same order.
    auto take = [&](int k, double c) {
      scratch.trial_costs[k] = c;
      within = c <= ceiling;
      sum += power_of(std::max(c, 0.0));
      within = within && sum < target;
    };
    if (wide) {
      for (int i = 0; i < count && within; i += 4) {
        double c[4];
        four_costs_(scratch.trial_points.data() + 4 * i, c);
        for (int l = 0; l < std::min(4, count - i) && within; ++l) take(i + l, c[l]);
      }
    } else {
      for (int k = 0; k < count && within; ++k) take(k, trial_cost<kInlineCost>(star[k]));
    }
    if (!within) continue;
    for (int k = 0; k < count; ++k) costs_.cost[star[k]] = scratch.trial_costs[k];
    return true;
  }
  x[0] = old[0];
  x[1] = old[1];
  x[2] = old[2];
  return false;
}

void Smoother::seed_sweep(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets) {
  // Jacobi: every node takes the gradient of its worst tet, then all move at once.
  const size_t count = nodes.size();
  std::vector<double> worst(count, -1), min_inradius(count, INFINITY);
  std::vector<Vec3> gradient(count, Vec3{0, 0, 0});
  double grad[12];
  for (size_t k = 0; k < count; ++k) {
    const int32_t v = nodes[k];
    mesh_.tets_around_node(v, star_, visited_);
    for (int32_t t : star_) {
      const int32_t* n = mesh_.tet(t);
      const double* p[4] = {std::as_const(mesh_).node(n[0]), std::as_const(mesh_).node(n[1]),
                            std::as_const(mesh_).node(n[2]), std::as_const(mesh_).node(n[3])};
      min_inradius[k] =
          std::min(min_inradius[k], quality::inscribed_radius(p[0], p[1], p[2], p[3]));
      if (costs_.cost[t] <= worst[k]) continue;
      worst[k] = costs_.cost[t];
      quality::cost_gradient(p[0], p[1], p[2], p[3], grad);
      const int i = local_index(n, v);
      gradient[k] = {grad[3 * i], grad[3 * i + 1], grad[3 * i + 2]};
    }
  }
  for (size_t k = 0; k < count; ++k) {
    Vec3 p = -1.0 * gradient[k];
    const double length = norm(p);
    const double delta = options_.beta * min_inradius[k];  // seed eq. 2.25
    if (length > 1) {
      p = (delta / length) * p;  // eq. 2.26
    } else if (length > delta) {
      p = delta * p;  // eq. 2.27
    }
    if (!(norm(p) > 0) || !std::isfinite(norm(p))) continue;
    double* x = mesh_.node(nodes[k]);
    x[0] += p.x;
    x[1] += p.y;
    x[2] += p.z;
    ++stats_.moves;
    moved_.push_back(nodes[k]);
  }
  for (int32_t v : nodes) {
    mesh_.tets_around_node(v, star_, visited_);
    for (int32_t t : star_) costs_.cost[t] = costs_.compute(mesh_, t);
    add_touched(star_.data(), static_cast<int>(star_.size()), touched_tets);
  }
}

}  // namespace tetmesh
