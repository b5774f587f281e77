#include "octo_server/export/exports.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/register_point_struct.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "octo_server/export/atomic_file.hpp"

namespace omni::detail {
// One occupied voxel as written to the PCD file.
struct PcdVoxelPoint {
  float x, y, z, occupancy, intensity;
};
}  // namespace omni::detail

// clang-format off
POINT_CLOUD_REGISTER_POINT_STRUCT(omni::detail::PcdVoxelPoint,
                                  (float, x, x)
                                  (float, y, y)
                                  (float, z, z)
                                  (float, occupancy, occupancy)
                                  (float, intensity, intensity))
// clang-format on

namespace omni {
namespace fs = std::filesystem;

namespace {

// Atomically writes path through an output stream; body returns false on a library failure.
void write_stream(const fs::path& path, const char* what, const std::function<bool(std::ostream&)>& body) {
  write_file_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + ": " + std::strerror(errno));
    if (!body(out)) throw std::runtime_error(std::string(what) + " failed");
    out.close();
    if (out.fail()) throw std::runtime_error("write to " + tmp.string() + " failed");
  });
}

// Shortest decimal that reads back as v, always with a decimal point (a YAML float everywhere).
std::string yaml_number(double v) {
  char buf[400];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  std::string s(buf, res.ptr);
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

unsigned char pgm_value(int8_t cell) {
  if (cell == SliceGrid::kOccupied) return kPgmOccupied;
  if (cell == SliceGrid::kFree) return kPgmFree;
  return kPgmUnknown;
}

// P5 image, row 0 = highest y.
std::string pgm_bytes(const SliceGrid& grid) {
  const int w = grid.empty() ? 1 : grid.width;
  const int h = grid.empty() ? 1 : grid.height;
  std::string out = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int row = 0; row < h; ++row) {
    for (int ix = 0; ix < w; ++ix) {
      out[header + static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(ix)] =
          static_cast<char>(pgm_value(grid.at(ix, h - 1 - row)));
    }
  }
  return out;
}

std::string slice_yaml(const SliceGrid& grid, const fs::path& pgm_path, const MapOptions& o) {
  return "image: " + nlohmann::json(pgm_path.filename().string()).dump() + "\n" +
         "resolution: " + yaml_number(grid.resolution_m) + "\n" + "origin: [" + yaml_number(grid.origin_x_m) + ", " +
         yaml_number(grid.origin_y_m) + ", 0.0]\n" + "negate: 0\n" +
         "occupied_thresh: " + yaml_number(o.slice_occupied_thresh) + "\n" +
         "free_thresh: " + yaml_number(o.slice_free_thresh) + "\n" + "mode: trinary\n";
}

pcl::PointCloud<detail::PcdVoxelPoint> occupied_voxels(const RadarMap& map) {
  const octomap::OcTree& tree = map.tree();
  const unsigned depth = tree.getTreeDepth();
  pcl::PointCloud<detail::PcdVoxelPoint> cloud;
  for (auto it = tree.begin_leafs(static_cast<unsigned char>(depth)); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k0 = it.getIndexKey();
    const int n = 1 << (depth - it.getDepth());
    const auto occupancy = static_cast<float>(it->getOccupancy());
    for (int dz = 0; dz < n; ++dz) {
      for (int dy = 0; dy < n; ++dy) {
        for (int dx = 0; dx < n; ++dx) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(k0[0] + dx),
                                     static_cast<octomap::key_type>(k0[1] + dy),
                                     static_cast<octomap::key_type>(k0[2] + dz));
          cloud.push_back({static_cast<float>(tree.keyToCoord(k[0])), static_cast<float>(tree.keyToCoord(k[1])),
                           static_cast<float>(tree.keyToCoord(k[2])), occupancy,
                           static_cast<float>(map.intensity_at(k))});
        }
      }
    }
  }
  return cloud;
}

}  // namespace

void check_slice_thresholds(const MapOptions& o) {
  const double unknown_occ = 1.0 - kPgmUnknown / 255.0;
  const double free_occ = 1.0 - kPgmFree / 255.0;
  if (!(o.slice_free_thresh > free_occ && o.slice_free_thresh <= unknown_occ)) {
    throw std::invalid_argument("map.slice_free_thresh = " + yaml_number(o.slice_free_thresh) +
                                " must lie in (1/255, 50/255 = 0.196]: nav2 reads unknown grey " +
                                "205 as occupancy 0.196 and would call it free");
  }
  if (!(o.slice_occupied_thresh >= unknown_occ && o.slice_occupied_thresh < 1.0)) {
    throw std::invalid_argument("map.slice_occupied_thresh = " + yaml_number(o.slice_occupied_thresh) +
                                " must lie in [50/255 = 0.196, 1)");
  }
}

void export_bt(const octomap::OcTree& tree, const fs::path& path) {
  write_stream(path, "octomap writeBinaryConst", [&tree](std::ostream& out) { return tree.writeBinaryConst(out); });
}

void export_ot(const octomap::OcTree& tree, const fs::path& path) {
  write_stream(path, "octomap write", [&tree](std::ostream& out) { return tree.write(out); });
}

void export_pcd(const RadarMap& map, const fs::path& path) {
  const pcl::PointCloud<detail::PcdVoxelPoint> cloud = occupied_voxels(map);
  write_file_atomically(path, [&cloud](const fs::path& tmp) {
    if (pcl::io::savePCDFileBinary(tmp.string(), cloud) != 0) {
      throw std::runtime_error("pcl::io::savePCDFileBinary failed");
    }
  });
}

void check_slice_grid(const SliceGrid& grid) {
  if (!(grid.resolution_m > 0.0) || grid.cells.size() != static_cast<std::size_t>(std::max(grid.width, 0)) *
                                                             static_cast<std::size_t>(std::max(grid.height, 0))) {
    throw std::invalid_argument("slice grid has no resolution or cells do not match its size");
  }
}

void export_slice(const SliceGrid& grid, const fs::path& pgm_path, const fs::path& yaml_path,
                  const MapOptions& options) {
  check_slice_thresholds(options);
  check_slice_grid(grid);
  write_file_atomically(pgm_path, pgm_bytes(grid));
  write_file_atomically(yaml_path, slice_yaml(grid, pgm_path, options));
}

void export_report(const nlohmann::json& report, const fs::path& path) {
  write_file_atomically(path, report.dump(2) + "\n");
}

}  // namespace omni

namespace omni {

namespace {

// The whole output of an OctoMap stream writer.
std::string stream_bytes(const char* what, const std::function<bool(std::ostream&)>& body) {
  std::ostringstream out(std::ios::binary);
  if (!body(out)) throw std::runtime_error(std::string(what) + " failed");
  return std::move(out).str();
}

}  // namespace

std::string bt_bytes(const octomap::OcTree& tree) {
  return stream_bytes("octomap writeBinaryConst", [&tree](std::ostream& out) { return tree.writeBinaryConst(out); });
}

std::string ot_bytes(const octomap::OcTree& tree) {
  return stream_bytes("octomap write", [&tree](std::ostream& out) { return tree.write(out); });
}

std::string pcd_bytes(const RadarMap& map) {
  // As pcl::PCDWriter::writeBinary lays a file out: its header, "DATA binary", packed fields.
  const pcl::PointCloud<detail::PcdVoxelPoint> cloud = occupied_voxels(map);
  std::string out = pcl::PCDWriter::generateHeader<detail::PcdVoxelPoint>(cloud) + "DATA binary\n";
  const std::size_t header = out.size();
  constexpr std::size_t kPointBytes = 5 * sizeof(float);
  out.resize(header + cloud.size() * kPointBytes);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const detail::PcdVoxelPoint& p = cloud[i];
    const float fields[5] = {p.x, p.y, p.z, p.occupancy, p.intensity};
    std::memcpy(out.data() + header + i * kPointBytes, fields, kPointBytes);
  }
  return out;
}

std::string slice_pgm_bytes(const SliceGrid& grid) {
  return pgm_bytes(grid);
}

std::string slice_yaml_text(const SliceGrid& grid, const std::string& image_name, const MapOptions& options) {
  check_slice_thresholds(options);
  return slice_yaml(grid, fs::path(image_name), options);
}

}  // namespace omni
