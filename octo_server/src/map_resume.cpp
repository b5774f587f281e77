#include "octo_server/map_resume.hpp"

#include <octomap/AbstractOcTree.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace omni {

std::unique_ptr<RadarMap> load_map_ot(const std::filesystem::path& ot_path, const MapOptions& options) {
  const std::string name = "--resume " + ot_path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(ot_path, ec)) throw MapLoadError(name + ": no such file");
  std::ifstream in(ot_path, std::ios::binary);
  if (!in) throw MapLoadError(name + ": cannot open: " + std::strerror(errno));
  // AbstractOcTree::read checks the "# Octomap OcTree file" header and builds the named type.
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
  if (!tree) throw MapLoadError(name + ": not a readable OctoMap .ot file (write it with octo_server's PREFIX.ot)");
  const auto* octree = dynamic_cast<const octomap::OcTree*>(tree.get());
  if (!octree) throw MapLoadError(name + ": holds a " + tree->getTreeType() + ", not an OcTree");
  try {
    return std::make_unique<RadarMap>(options, *octree);
  } catch (const std::invalid_argument& e) {
    throw MapLoadError(name + ": " + e.what());
  }
}

}  // namespace omni
