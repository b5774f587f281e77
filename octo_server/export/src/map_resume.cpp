#include "octo_server/export/map_resume.hpp"

#include <octomap/AbstractOcTree.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "octo_server/export/hit_views_file.hpp"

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
