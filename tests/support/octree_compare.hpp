#pragma once
// Test helper: compares two OcTrees leaf by leaf (key, depth and log-odds).

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

namespace omni::test {

// "" when both trees hold the same leaves (same keys at the same depths) with log-odds within
// `tolerance`; otherwise the first difference found and the leaf counts.
inline std::string octree_difference(const octomap::OcTree& a, const octomap::OcTree& b, float tolerance = 0.0f) {
  auto leaves = [](const octomap::OcTree& t) {
    std::unordered_map<std::uint64_t, std::pair<unsigned, float>> m;
    for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
      const octomap::OcTreeKey k = it.getKey();
      const std::uint64_t id = (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | k[2];
      m[id * 17 + it.getDepth()] = {it.getDepth(), it->getLogOdds()};
    }
    return m;
  };
  if (a.getResolution() != b.getResolution()) return "resolutions differ";
  const auto la = leaves(a), lb = leaves(b);
  const std::string counts = " (" + std::to_string(la.size()) + " vs " + std::to_string(lb.size()) + " leaves)";
  for (const auto& [id, v] : la) {
    const auto it = lb.find(id);
    if (it == lb.end()) return "a leaf of the first tree is missing in the second" + counts;
    if (!(std::abs(it->second.second - v.second) <= tolerance))
      return "log-odds differ: " + std::to_string(v.second) + " vs " + std::to_string(it->second.second) + counts;
  }
  if (la.size() != lb.size()) return "the second tree has more leaves" + counts;
  return "";
}

}  // namespace omni::test
