#include "throng/navmesh/abstraction.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <span>
#include <utility>

namespace throng::navmesh {

namespace {

using Ids = std::vector<std::uint32_t>;
constexpr std::uint32_t kNone = AbstractNode::kNone;

// L&D 2004 §3.2: p(c) = arity(c)·(arity(c) − 1), the number of paths traversing c.
std::int64_t traversals(std::size_t arity) {
  const auto a = static_cast<std::int64_t>(arity);
  return a * (a - 1);
}

void erase_sorted(Ids& ids, std::uint32_t id) {
  auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it != ids.end() && *it == id) ids.erase(it);
}

// Builds the tree bottom-up over the "current level of abstraction": the
// active nodes (those without a parent yet), each with the sorted list of its
// distinct active neighbours. A merge replaces its children by the new node
// everywhere, so the arity of a node is always the size of its list.
class TreeBuilder {
 public:
  TreeBuilder(const CellMesh& mesh, const Topology& topology);
  AbstractionTree build();

 private:
  bool collapse_chains();   // step 1
  bool merge_dead_ends();   // step 2
  bool merge_passages();    // step 3
  bool merge_crossroads();  // step 4
  void join_components();

  std::uint32_t merge(std::uint32_t a, std::uint32_t b);
  std::uint32_t merge_balanced(std::span<const std::uint32_t> chain);
  Ids trace_chain(std::uint32_t start, const std::vector<bool>& in_chain, std::vector<bool>& visited) const;
  std::uint32_t next_in_chain(std::uint32_t node, std::uint32_t previous, const std::vector<bool>& in_chain) const;
  std::int64_t added_paths(std::uint32_t a, std::uint32_t b) const;
  std::size_t union_arity(std::uint32_t a, std::uint32_t b) const;
  std::size_t arity(std::uint32_t node) const { return neighbours_[node].size(); }
  bool is_chain_node(std::uint32_t node) const { return arity(node) == 1 || arity(node) == 2; }
  bool is_crossroads(std::uint32_t node) const { return arity(node) > 2; }
  void refresh_active();

  AbstractionTree tree_;
  std::vector<Ids> neighbours_;     // per node; emptied once the node has a parent
  std::vector<bool> active_;        // per node: no parent yet
  Ids active_list_;                 // the active nodes, ascending
  std::uint32_t listed_until_ = 0;  // nodes below this id have been considered for active_list_
};

TreeBuilder::TreeBuilder(const CellMesh& mesh, const Topology& topology) {
  const auto cell_count = static_cast<std::uint32_t>(mesh.cells.size());
  tree_.leaf_count = cell_count;
  tree_.nodes.resize(cell_count);
  neighbours_.resize(cell_count);
  active_.assign(cell_count, true);
  for (std::uint32_t c = 0; c < cell_count; ++c) {
    AbstractNode& leaf = tree_.nodes[c];
    for (std::uint32_t p : topology.cell_portals[c]) {
      const Portal& portal = mesh.portals[p];
      if (portal.cells[0] == portal.cells[1]) continue;  // both sides inside: not a boundary
      leaf.boundary_portals.push_back(p);
      neighbours_[c].push_back(portal.cells[0] == c ? portal.cells[1] : portal.cells[0]);
    }
    std::sort(leaf.boundary_portals.begin(), leaf.boundary_portals.end());
    Ids& n = neighbours_[c];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
}

// The four steps of L&D 2004 §3.2. Going back to step 1 after any merge of
// steps 2–4 is a superset of the paper's "back to 1 if dead ends or passages
// appear": step 1 is a no-op when none did. Every pass that loops merges at
// least one pair, so the loop ends; it ends only when no step applies, which
// leaves exactly the closed nodes (one per connected component).
AbstractionTree TreeBuilder::build() {
  for (;;) {
    const bool collapsed = collapse_chains();
    if (merge_dead_ends()) continue;
    if (merge_passages()) continue;
    if (merge_crossroads()) continue;
    // Collapsing a chain can lower a crossroads touching it twice into a
    // passage, making a new chain: only stop once step 1 found nothing.
    if (!collapsed) break;
  }
  join_components();
  return std::move(tree_);
}

void TreeBuilder::refresh_active() {
  std::erase_if(active_list_, [this](std::uint32_t n) { return !active_[n]; });
  // Nodes created since the last refresh have larger ids: appending keeps the order.
  for (auto n = listed_until_; n < active_.size(); ++n)
    if (active_[n]) active_list_.push_back(n);
  listed_until_ = static_cast<std::uint32_t>(active_.size());
}

// A new node whose children are a and b (adjacent active nodes).
std::uint32_t TreeBuilder::merge(std::uint32_t a, std::uint32_t b) {
  const auto id = static_cast<std::uint32_t>(tree_.nodes.size());
  AbstractNode node;
  node.children = {a, b};
  node.height = 1 + std::max(tree_.nodes[a].height, tree_.nodes[b].height);
  // A portal between a and b is in both boundaries and becomes internal.
  const Ids& pa = tree_.nodes[a].boundary_portals;
  const Ids& pb = tree_.nodes[b].boundary_portals;
  std::set_symmetric_difference(pa.begin(), pa.end(), pb.begin(), pb.end(), std::back_inserter(node.boundary_portals));
  tree_.nodes[a].parent = id;
  tree_.nodes[b].parent = id;
  tree_.nodes.push_back(std::move(node));

  Ids merged;
  std::set_union(neighbours_[a].begin(), neighbours_[a].end(), neighbours_[b].begin(), neighbours_[b].end(),
                 std::back_inserter(merged));
  erase_sorted(merged, a);
  erase_sorted(merged, b);
  for (std::uint32_t x : merged) {
    erase_sorted(neighbours_[x], a);
    erase_sorted(neighbours_[x], b);
    neighbours_[x].push_back(id);  // the newest id is the largest: the list stays sorted
  }
  neighbours_[a] = Ids();
  neighbours_[b] = Ids();
  neighbours_.push_back(std::move(merged));
  active_[a] = false;
  active_[b] = false;
  active_.push_back(true);
  return id;
}

// L&D 2004 §3.2 step 1: a chain becomes one abstract cell "built as a
// balanced binary tree"; halving the order keeps every subtree a contiguous,
// hence connected, piece of the chain.
std::uint32_t TreeBuilder::merge_balanced(std::span<const std::uint32_t> chain) {
  if (chain.size() == 1) return chain.front();
  const std::size_t half = chain.size() / 2;
  const std::uint32_t left = merge_balanced(chain.first(half));
  const std::uint32_t right = merge_balanced(chain.subspan(half));
  return merge(left, right);
}

// The first chain neighbour of node other than previous, or none.
std::uint32_t TreeBuilder::next_in_chain(std::uint32_t node, std::uint32_t previous,
                                         const std::vector<bool>& in_chain) const {
  for (std::uint32_t n : neighbours_[node])
    if (n != previous && n < in_chain.size() && in_chain[n]) return n;
  return kNone;
}

// The maximal chain through start, in order. Chain nodes have at most two
// neighbours, so the chain is a path, or a ring when it has no end (a ring
// corridor: a whole component without crossroads).
Ids TreeBuilder::trace_chain(std::uint32_t start, const std::vector<bool>& in_chain, std::vector<bool>& visited) const {
  std::uint32_t end = start;
  for (std::uint32_t previous = kNone;;) {
    const std::uint32_t next = next_in_chain(end, previous, in_chain);
    if (next == kNone || next == start) break;
    previous = end;
    end = next;
  }
  Ids chain{end};
  visited[end] = true;
  for (std::uint32_t previous = kNone, node = end;;) {
    const std::uint32_t next = next_in_chain(node, previous, in_chain);
    if (next == kNone || visited[next]) break;
    chain.push_back(next);
    visited[next] = true;
    previous = node;
    node = next;
  }
  return chain;
}

// Step 1, over the chain nodes as they are when the step starts. Different
// chains are never adjacent (they would be one chain), so collapsing one
// leaves the others intact; it can turn a crossroads touching it twice into a
// passage, which the snapshot keeps out of this pass.
bool TreeBuilder::collapse_chains() {
  refresh_active();
  std::vector<bool> in_chain(tree_.nodes.size(), false), visited(tree_.nodes.size(), false);
  for (std::uint32_t node : active_list_) in_chain[node] = is_chain_node(node);
  bool changed = false;
  const Ids snapshot = active_list_;
  for (std::uint32_t node : snapshot) {
    if (visited[node] || !in_chain[node]) continue;
    const Ids chain = trace_chain(node, in_chain, visited);
    if (chain.size() < 2) continue;
    merge_balanced(chain);
    changed = true;
  }
  return changed;
}

// Step 2: every dead end merges with its crossroads (several dead ends of one
// crossroads merge one after the other, in id order).
bool TreeBuilder::merge_dead_ends() {
  refresh_active();
  Ids dead_ends;
  for (std::uint32_t node : active_list_)
    if (arity(node) == 1 && is_crossroads(neighbours_[node].front())) dead_ends.push_back(node);
  for (std::uint32_t dead_end : dead_ends) merge(neighbours_[dead_end].front(), dead_end);
  return !dead_ends.empty();
}

// Step 3: every passage merges with one adjacent crossroads, the one adding
// the fewest traversals (ties: the lower id), judged on the current state.
bool TreeBuilder::merge_passages() {
  refresh_active();
  const Ids snapshot = active_list_;
  bool changed = false;
  for (std::uint32_t passage : snapshot) {
    if (!active_[passage] || arity(passage) != 2) continue;
    std::uint32_t best = kNone;
    std::int64_t best_add = 0;
    for (std::uint32_t n : neighbours_[passage]) {
      if (!is_crossroads(n)) continue;
      const std::int64_t add = added_paths(passage, n);
      if (best == kNone || add < best_add) {
        best = n;
        best_add = add;
      }
    }
    if (best == kNone) continue;
    merge(best, passage);
    changed = true;
  }
  return changed;
}

// Step 4: all disjoint pairs of adjacent crossroads with the minimal add,
// taken greedily in (lower id, higher id) order.
bool TreeBuilder::merge_crossroads() {
  refresh_active();
  struct Pair {
    std::int64_t add;
    std::uint32_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::uint32_t a : active_list_) {
    if (!is_crossroads(a)) continue;
    for (std::uint32_t b : neighbours_[a])
      if (b > a && is_crossroads(b)) pairs.push_back({added_paths(a, b), a, b});
  }
  if (pairs.empty()) return false;
  std::int64_t minimum = pairs.front().add;
  for (const Pair& pair : pairs) minimum = std::min(minimum, pair.add);
  std::vector<bool> used(tree_.nodes.size(), false);
  for (const Pair& pair : pairs) {
    if (pair.add != minimum || used[pair.a] || used[pair.b]) continue;
    used[pair.a] = used[pair.b] = true;
    merge(pair.a, pair.b);
  }
  return true;
}

// add(a, b) = p(a ∪ b) − p(a) − p(b), L&D 2004 §3.2.
std::int64_t TreeBuilder::added_paths(std::uint32_t a, std::uint32_t b) const {
  return traversals(union_arity(a, b)) - traversals(arity(a)) - traversals(arity(b));
}

// Distinct neighbours of a ∪ b, a and b themselves excluded.
std::size_t TreeBuilder::union_arity(std::uint32_t a, std::uint32_t b) const {
  const Ids& na = neighbours_[a];
  const Ids& nb = neighbours_[b];
  std::size_t count = 0, i = 0, j = 0;
  while (i < na.size() || j < nb.size()) {
    std::uint32_t next;
    if (j == nb.size() || (i < na.size() && na[i] < nb[j])) {
      next = na[i++];
    } else if (i == na.size() || nb[j] < na[i]) {
      next = nb[j++];
    } else {
      next = na[i++];
      ++j;
    }
    if (next != a && next != b) ++count;
  }
  return count;
}

// What is left is one closed node per connected component; several are joined
// under one root, the only node whose leaves need not be connected.
void TreeBuilder::join_components() {
  refresh_active();
  if (active_list_.empty()) return;
  if (active_list_.size() == 1) {
    tree_.root = active_list_.front();
  } else {
    AbstractNode root;
    root.children = active_list_;
    tree_.root = static_cast<std::uint32_t>(tree_.nodes.size());
    for (std::uint32_t child : root.children) {
      tree_.nodes[child].parent = tree_.root;
      root.height = std::max(root.height, tree_.nodes[child].height + 1);
    }
    tree_.nodes.push_back(std::move(root));
  }
  tree_.depth = tree_.nodes[tree_.root].height;
}

}  // namespace

AbstractionTree build_abstraction(const CellMesh& mesh, const Topology& topology) {
  return TreeBuilder(mesh, topology).build();
}

}  // namespace throng::navmesh
