#include "octo_server/export/hit_views_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <vector>

namespace omni {
namespace {

constexpr std::string_view kMagic = "omni-hit-views 1\n";

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the hosts this runs on are little-endian (x86-64, arm64)
  out.append(b, sizeof(T));
}

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  template <class T>
  T get(const char* what) {
    if (bytes_.size() - pos_ < sizeof(T))
      throw HitViewsError(name_ + ": truncated at byte " + std::to_string(pos_) + " (reading " + what + ")");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void expect(std::string_view magic) {
    if (bytes_.substr(0, magic.size()) != magic)
      throw HitViewsError(name_ + ": byte 0: not a hit-views file (expected the line \"omni-hit-views 1\")");
    pos_ = magic.size();
  }
  std::size_t pos() const { return pos_; }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string hit_views_bytes(const RadarMap& map) {
  // Sorted by key: the same map gives the same bytes whatever its insertion history.
  std::vector<std::pair<octomap::OcTreeKey, const RadarMap::HitViews*>> all;
  for (const auto& [key, views] : map.all_hit_views()) all.emplace_back(key, &views);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first[2], a.first[1], a.first[0]) < std::tie(b.first[2], b.first[1], b.first[0]);
  });
  std::string out(kMagic);
  put<double>(out, map.options().resolution_m);
  put<std::uint64_t>(out, all.size());
  for (const auto& [key, views_ptr] : all) {
    const RadarMap::HitViews& views = *views_ptr;
    for (int i = 0; i < 3; ++i) put<std::uint16_t>(out, key[i]);
    put<std::uint8_t>(out, static_cast<std::uint8_t>(views.n));
    for (int i = 0; i < views.n; ++i)
      for (int j = 0; j < 3; ++j) put<float>(out, views.dir[i][j]);
  }
  return out;
}

void load_hit_views(std::string_view bytes, const std::string& name, RadarMap& map) {
  Reader r(bytes, name);
  r.expect(kMagic);
  const double res = r.get<double>("resolution_m");
  if (!(std::abs(res - map.options().resolution_m) <= 1e-9 * map.options().resolution_m))
    throw HitViewsError(name + ": byte " + std::to_string(kMagic.size()) + ": resolution " + std::to_string(res) +
                        " differs from map.resolution_m " + std::to_string(map.options().resolution_m));
  const auto count = r.get<std::uint64_t>("count");
  std::vector<std::pair<octomap::OcTreeKey, RadarMap::HitViews>> parsed;
  for (std::uint64_t k = 0; k < count; ++k) {
    octomap::OcTreeKey key;
    for (int i = 0; i < 3; ++i) key[i] = r.get<std::uint16_t>("a voxel key");
    const std::size_t at = r.pos();
    const int n = r.get<std::uint8_t>("a direction count");
    if (n < 1 || n > RadarMap::kMaxHitViews)
      throw HitViewsError(name + ": byte " + std::to_string(at) + ": " + std::to_string(n) + " directions (1 .. " +
                          std::to_string(RadarMap::kMaxHitViews) + " allowed)");
    RadarMap::HitViews views;
    views.n = n;
    for (int i = 0; i < n; ++i) {
      const std::size_t dir_at = r.pos();
      for (int j = 0; j < 3; ++j) views.dir[i][j] = r.get<float>("a direction");
      if (!(std::abs(views.dir[i].norm() - 1.0f) < 1e-3f))
        throw HitViewsError(name + ": byte " + std::to_string(dir_at) + ": a direction that is not a unit vector");
    }
    parsed.emplace_back(key, views);
  }
  if (!r.done())
    throw HitViewsError(name + ": byte " + std::to_string(r.pos()) + ": data after the last of " +
                        std::to_string(count) + " records");
  for (const auto& [key, views] : parsed) map.set_hit_views(key, views);
}

std::string hit_views_path_for_ot(const std::string& ot_path) {
  std::string prefix = ot_path;
  if (prefix.size() >= 3 && prefix.compare(prefix.size() - 3, 3, ".ot") == 0) prefix.resize(prefix.size() - 3);
  return prefix + "_views.bin";
}

}  // namespace omni
