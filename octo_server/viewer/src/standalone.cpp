#include "octo_server/viewer/standalone.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/viewer/map_views.hpp"
#include "octo_server/viewer/page.hpp"

namespace omni {
namespace {

nlohmann::json truth_json(const GroundTruth& truth) {
  nlohmann::json objects = nlohmann::json::array();
  for (const TruthObject& o : truth.objects) {
    nlohmann::json j = {{"name", o.name},
                        {"kind", std::string(object_kind_name(o.kind))},
                        {"z_min_m", o.z_min_m},
                        {"z_max_m", o.z_max_m}};
    if (o.kind == ObjectKind::Wall) {
      j["a_xy"] = {o.a_xy.x(), o.a_xy.y()};
      j["b_xy"] = {o.b_xy.x(), o.b_xy.y()};
    } else {
      j["center_xy"] = {o.center_xy.x(), o.center_xy.y()};
      j["radius_m"] = o.radius_m;
    }
    objects.push_back(std::move(j));
  }
  return objects;
}

// The file's bytes, or nullopt when it cannot be read.
std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return s.str();
}

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int shift : {18, 12, 6, 0}) out.push_back(kAlphabet[(v >> shift) & 63]);
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

nlohmann::json standalone_data(const StandaloneView& view) {
  if (!view.map || !view.slice) throw std::invalid_argument("standalone_data: a map and its slice are needed");
  const SliceGrid& s = *view.slice;
  const std::string voxels = voxel_bytes(*view.map);
  nlohmann::json figures = nlohmann::json::array();
  for (const std::filesystem::path& f : view.figures)
    if (const auto png = read_file(f))
      figures.push_back({{"name", f.filename().string()}, {"png_base64", base64(*png)}});
  return {{"title", view.title},
          {"slice",
           {{"png_base64", base64(slice_png_bytes(s))},
            {"origin_x_m", s.origin_x_m},
            {"origin_y_m", s.origin_y_m},
            {"resolution_m", s.resolution_m},
            {"width", s.empty() ? 1 : s.width},
            {"height", s.empty() ? 1 : s.height}}},
          {"voxels",
           {{"base64", base64(voxels)},
            {"count", voxels.size() / (kVoxelFloats * sizeof(float))},
            {"resolution_m", view.map->tree().getResolution()}}},
          {"path", view.path ? view.path->to_json() : PosePath().to_json()},
          {"truth", view.truth ? truth_json(*view.truth) : nlohmann::json(nullptr)},
          {"summary", view.summary},
          {"figures", std::move(figures)}};
}

nlohmann::json standalone_summary(const nlohmann::json& report) {
  nlohmann::json s = nlohmann::json::object();
  if (!report.is_object()) return s;
  for (const char* key : {"source", "error", "interrupted", "quality", "map", "timing", "live"})
    if (report.contains(key)) s[key] = report[key];
  if (report.contains("counts")) {
    nlohmann::json counts = nlohmann::json::object();
    for (const char* key : {"frames", "detections", "mapped", "voxel_updates", "free_space_updates"})
      if (report["counts"].contains(key)) counts[key] = report["counts"][key];
    s["counts"] = counts;
  }
  return s;
}

void write_standalone_html(const StandaloneView& view, const std::filesystem::path& path) {
  write_file_atomically(path, viewer_page(standalone_data(view)));
}

}  // namespace omni
