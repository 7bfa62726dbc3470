// Validation rule: every cycle of the graph passes a feedback edge (Tarjan's strongly
// connected components over the non-feedback edges; one concrete cycle is reported per
// component).
#include <algorithm>
#include <functional>

#include "config/validate_rules.hpp"

namespace mcdt::config_detail {
namespace {

using Graph = std::vector<std::vector<std::size_t>>;

/// Components with a cycle: more than one node, or a node feeding itself.
std::vector<std::vector<std::size_t>> cyclic_components(const Graph& succ) {
  const std::size_t n = succ.size();
  std::vector<int> idx(n, -1), low(n, 0);
  std::vector<bool> on(n, false);
  std::vector<std::size_t> stack;
  int counter = 0;
  std::vector<std::vector<std::size_t>> out;
  std::function<void(std::size_t)> strong = [&](std::size_t v) {
    idx[v] = low[v] = counter++;
    stack.push_back(v);
    on[v] = true;
    for (std::size_t w : succ[v]) {
      if (idx[w] < 0) {
        strong(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on[w]) {
        low[v] = std::min(low[v], idx[w]);
      }
    }
    if (low[v] != idx[v]) return;
    std::vector<std::size_t> comp;
    std::size_t w;
    do {
      w = stack.back();
      stack.pop_back();
      on[w] = false;
      comp.push_back(w);
    } while (w != v);
    const bool self = std::find(succ[v].begin(), succ[v].end(), v) != succ[v].end();
    if (comp.size() > 1 || self) out.push_back(comp);
  };
  for (std::size_t v = 0; v < n; ++v)
    if (idx[v] < 0) strong(v);
  return out;
}

/// One cycle through `comp`, from its first node in file order back to it.
std::vector<std::size_t> one_cycle(const Graph& succ, std::vector<std::size_t> comp) {
  std::sort(comp.begin(), comp.end());
  const std::set<std::size_t> in_comp(comp.begin(), comp.end());
  const std::size_t start = comp.front();
  std::vector<std::size_t> path{start};
  std::set<std::size_t> seen{start};
  std::function<bool(std::size_t)> walk = [&](std::size_t v) {
    for (std::size_t w : succ[v]) {
      if (!in_comp.count(w)) continue;
      if (w == start) return true;
      if (!seen.insert(w).second) continue;
      path.push_back(w);
      if (walk(w)) return true;
      path.pop_back();
    }
    return false;
  };
  walk(start);
  path.push_back(start);
  return path;
}

}  // namespace

void check_cycles(Validation& v) {
  for (auto& comp : cyclic_components(v.successors)) {
    std::vector<std::string> names;
    for (std::size_t i : one_cycle(v.successors, comp)) names.push_back(v.spec.nodes[i].name);
    const NodeSpec& first = v.spec.nodes[*std::min_element(comp.begin(), comp.end())];  // components are not empty
    v.found.add(Diagnostic::error(first.mark).for_node(first.name, first.type)
                    .saying("cycle not broken by a feedback edge: " + join_list(names, " -> "))
                    .with_fix("mark one of its inputs `feedback: true` (with max_staleness_ms) to close the loop"));
  }
}

}  // namespace mcdt::config_detail
