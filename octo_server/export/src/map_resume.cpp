#include "octo_server/export/map_resume.hpp"

#include <octomap/AbstractOcTree.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "octo_server/export/hit_views_file.hpp"

namespace omni {

namespace {

constexpr unsigned kTreeDepth = 16;  // OcTree levels below the root

// What AbstractOcTree::read would trip over in `bytes`, or "" when it can read them: the header
// parsed as octomap parses it (the line "# Octomap OcTree file", then "id", "size", "res" and
// comment lines up to "data"), then the node stream walked without recursion, each OcTree node a
// 4-byte log-odds value and a byte of child flags. octomap recurses once per set flag without a
// depth limit or an end-of-file check, so a corrupt stream overflows the stack (fuzz_ot's find);
// here a node below the 16 levels or one cut by the end of the file is refused first.
// `tree_id` receives the header's tree type.
std::string ot_problem(const std::string& bytes, std::string& tree_id) {
  std::istringstream s(bytes);
  std::string line;
  if (!std::getline(s, line) || line.compare(0, 21, "# Octomap OcTree file") != 0)
    return "not a readable OctoMap .ot file (write it with octo_server's PREFIX.ot)";
  std::string token;
  std::size_t size = 0;
  auto skip_line = [&s] {
    char c = 0;
    do c = static_cast<char>(s.get());
    while (s.good() && c != '\n');
  };
  bool data = false;
  while (s.good()) {
    s >> token;
    if (token == "data") {
      skip_line();
      data = true;
      break;
    }
    if (token.compare(0, 1, "#") == 0 || (token != "id" && token != "size" && token != "res")) {
      skip_line();
    } else if (token == "id") {
      s >> tree_id;
    } else if (token == "size") {
      s >> size;
    } else {
      double res = 0.0;
      s >> res;
    }
  }
  if (!data || tree_id.empty()) return "not a readable OctoMap .ot file (its header lacks \"id\" or \"data\")";
  if (tree_id != "OcTree" || size == 0) return "";  // read as octomap does: another type, or no nodes
  // octomap reads the nodes even from a stream its header skip left at the end of the file, and
  // then recurses on child flags it never read (fuzz_ot's second find): the "data" line must end
  // before the file does.
  const std::streampos data_at = s.good() ? s.tellg() : std::streampos(-1);
  if (data_at < 0 || static_cast<std::size_t>(data_at) >= bytes.size())
    return "the file ends in its \"data\" line: it holds no node data";
  std::size_t pos = static_cast<std::size_t>(data_at);
  std::vector<unsigned> depths{0};  // nodes still to read, by depth
  std::size_t nodes = 0;
  while (!depths.empty()) {
    const unsigned depth = depths.back();
    depths.pop_back();
    if (bytes.size() - pos < 5) return "the node data ends inside node " + std::to_string(nodes);
    const auto children = static_cast<unsigned char>(bytes[pos + 4]);
    pos += 5;
    ++nodes;
    if (children != 0 && depth == kTreeDepth)
      return "node " + std::to_string(nodes - 1) + " has children below the tree's " + std::to_string(kTreeDepth) +
             " levels";
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) depths.push_back(depth + 1);
  }
  return "";
}

}  // namespace

std::unique_ptr<RadarMap> load_map_ot(const std::filesystem::path& ot_path, const MapOptions& options) {
  const std::string name = "--resume " + ot_path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(ot_path, ec)) throw MapLoadError(name + ": no such file");
  std::ifstream file(ot_path, std::ios::binary);
  if (!file) throw MapLoadError(name + ": cannot open: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::string tree_id;
  if (const std::string problem = ot_problem(bytes, tree_id); !problem.empty())
    throw MapLoadError(name + ": " + problem);
  if (tree_id != "OcTree") throw MapLoadError(name + ": holds a " + tree_id + ", not an OcTree");
  // AbstractOcTree::read checks the "# Octomap OcTree file" header and builds the named type.
  std::istringstream in(bytes);
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
  if (!tree) throw MapLoadError(name + ": not a readable OctoMap .ot file (write it with octo_server's PREFIX.ot)");
  const auto* octree = dynamic_cast<const octomap::OcTree*>(tree.get());
  if (!octree) throw MapLoadError(name + ": holds a " + tree->getTreeType() + ", not an OcTree");
  std::unique_ptr<RadarMap> map;
  try {
    map = std::make_unique<RadarMap>(options, *octree);
  } catch (const std::invalid_argument& e) {
    throw MapLoadError(name + ": " + e.what());
  }
  // The hit directions saved beside it (PREFIX_views.bin); without them every voxel starts with
  // none, so misses count against it until it is hit again.
  const std::filesystem::path views_path = hit_views_path_for_ot(ot_path.string());
  if (std::filesystem::is_regular_file(views_path, ec)) {
    std::ifstream vin(views_path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(vin)), std::istreambuf_iterator<char>());
    if (!vin.good() && !vin.eof())
      throw MapLoadError("--resume " + views_path.string() + ": cannot read: " + std::strerror(errno));
    try {
      load_hit_views(bytes, "--resume " + views_path.string(), *map);
    } catch (const HitViewsError& e) {
      throw MapLoadError(e.what());
    }
  }
  return map;
}

}  // namespace omni
