#include "octo_server/figures/data.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "octo_server/export/atomic_file.hpp"

namespace omni {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kFormat = "omni-figdata";
constexpr int kVersion = 1;

// Little-endian bytes of trivially copyable values.
template <typename T>
std::vector<std::uint8_t> to_le_bytes(const std::vector<T>& values) {
  std::vector<std::uint8_t> out(values.size() * sizeof(T));
  for (std::size_t i = 0; i < values.size(); ++i) {
    auto bytes = std::bit_cast<std::array<std::uint8_t, sizeof(T)>>(values[i]);
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    std::memcpy(out.data() + i * sizeof(T), bytes.data(), sizeof(T));
  }
  return out;
}

template <typename T>
std::vector<T> from_le_bytes(const json::binary_t& bytes, const std::string& where) {
  if (bytes.size() % sizeof(T) != 0)
    throw FigureDataError(where + ": " + std::to_string(bytes.size()) + " bytes is not a multiple of " +
                          std::to_string(sizeof(T)));
  std::vector<T> out(bytes.size() / sizeof(T));
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::array<std::uint8_t, sizeof(T)> b;
    std::memcpy(b.data(), bytes.data() + i * sizeof(T), sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b.begin(), b.end());
    out[i] = std::bit_cast<T>(b);
  }
  return out;
}

json truth_to_json(const std::vector<TruthObject>& objects) {
  json arr = json::array();
  for (const TruthObject& o : objects) {
    arr.push_back({{"name", o.name},
                   {"kind", std::string(object_kind_name(o.kind))},
                   {"material", o.material},
                   {"center", {o.center_xy.x(), o.center_xy.y()}},
                   {"radius_m", o.radius_m},
                   {"a", {o.a_xy.x(), o.a_xy.y()}},
                   {"b", {o.b_xy.x(), o.b_xy.y()}},
                   {"z_min_m", o.z_min_m},
                   {"z_max_m", o.z_max_m}});
  }
  return arr;
}

// Reads key `k` of object `j`, naming file and key path on failure.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const json& at(const json& j, const std::string& k, const std::string& path) const {
    if (!j.is_object() || !j.contains(k)) throw FigureDataError(file_ + ": missing key '" + path + k + "'");
    return j.at(k);
  }
  template <typename T>
  T get(const json& j, const std::string& k, const std::string& path = "") const {
    try {
      return at(j, k, path).get<T>();
    } catch (const json::exception& e) {
      throw FigureDataError(file_ + ": key '" + path + k + "': " + e.what());
    }
  }
  template <typename T>
  std::vector<T> array(const json& j, const std::string& k) const {
    const json& v = at(j, k, "");
    if (!v.is_binary()) throw FigureDataError(file_ + ": key '" + k + "' is not a binary string");
    return from_le_bytes<T>(v.get_binary(), file_ + ": key '" + k + "'");
  }
  Vec2 vec2(const json& j, const std::string& k, const std::string& path) const {
    const auto v = get<std::vector<double>>(j, k, path);
    if (v.size() != 2) throw FigureDataError(file_ + ": key '" + path + k + "' must hold 2 numbers");
    return {v[0], v[1]};
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

ObjectKind parse_kind(const std::string& s, const std::string& where) {
  for (const auto& [name, kind] : kObjectKinds)
    if (s == name) return kind;
  throw FigureDataError(where + ": unknown kind '" + s + "'");
}

}  // namespace

fs::path figure_data_path(const std::string& prefix) {
  return fs::path(prefix + "_figdata.cbor");
}

void validate_figure_data(const FigureData& d, const std::string& what_for) {
  auto fail = [&](const std::string& msg) { throw FigureDataError(what_for + ": " + msg); };
  const MileageGrid& g = d.grid;
  if (g.n_rows < 0 || g.n_bins < 0) fail("grid: negative size");
  if (g.cells() > 0 && !(g.row_m > 0.0 && g.bin_m > 0.0)) fail("grid: row_m and bin_m must be > 0");
  if (d.energy_v.size() != g.cells()) fail("energy_v: size does not match n_rows * n_bins");
  if (d.ratio.size() != g.cells()) fail("ratio: size does not match n_rows * n_bins");
  if (d.doa_deg.size() != g.cells()) fail("doa_deg: size does not match n_rows * n_bins");
  const SliceGrid& s = d.slice;
  if (s.width < 0 || s.height < 0) fail("slice: negative size");
  if (s.cells.size() != static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height))
    fail("slice.cells: size does not match width * height");
  if (!s.empty() && !(s.resolution_m > 0.0)) fail("slice.resolution_m must be > 0");
  for (const OccupiedCell& c : d.occupied)
    if (c.ix < 0 || c.iy < 0 || c.ix >= s.width || c.iy >= s.height) fail("occupied: cell outside the slice");
  if (d.lidar) {
    const SliceGrid& l = *d.lidar;
    if (l.width < 0 || l.height < 0) fail("lidar: negative size");
    if (l.cells.size() != static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height))
      fail("lidar_cells: size does not match width * height");
    if (!l.empty() && !(l.resolution_m > 0.0)) fail("lidar.resolution_m must be > 0");
  }
}

void save_figure_data(const FigureData& d, const fs::path& path) {
  validate_figure_data(d, path.string());
  std::vector<double> path_xy;
  path_xy.reserve(2 * d.path_xy.size());
  for (const Vec2& p : d.path_xy) path_xy.insert(path_xy.end(), {p.x(), p.y()});
  std::vector<std::int32_t> occ_index;
  std::vector<float> occ_value;
  for (const OccupiedCell& c : d.occupied) {
    occ_index.insert(occ_index.end(), {c.ix, c.iy});
    occ_value.push_back(c.intensity_v);
  }
  const json j = {
      {"format", kFormat},
      {"version", kVersion},
      {"run_name", d.run_name},
      {"source", d.source},
      {"d_mute_m", d.d_mute_m},
      {"grid",
       {{"n_rows", d.grid.n_rows}, {"n_bins", d.grid.n_bins}, {"row_m", d.grid.row_m}, {"bin_m", d.grid.bin_m}}},
      {"energy_v", json::binary(to_le_bytes(d.energy_v))},
      {"range_compensated", d.range_compensated},
      {"ratio", json::binary(to_le_bytes(d.ratio))},
      {"doa_deg", json::binary(to_le_bytes(d.doa_deg))},
      {"path_xy", json::binary(to_le_bytes(path_xy))},
      {"slice",
       {{"resolution_m", d.slice.resolution_m},
        {"origin_x_m", d.slice.origin_x_m},
        {"origin_y_m", d.slice.origin_y_m},
        {"width", d.slice.width},
        {"height", d.slice.height}}},
      {"slice_cells", json::binary(to_le_bytes(d.slice.cells))},
      {"occupied_ixy", json::binary(to_le_bytes(occ_index))},
      {"occupied_v", json::binary(to_le_bytes(occ_value))},
      {"truth", d.truth ? truth_to_json(*d.truth) : json(nullptr)},
      {"lidar", d.lidar ? json{{"resolution_m", d.lidar->resolution_m},
                               {"origin_x_m", d.lidar->origin_x_m},
                               {"origin_y_m", d.lidar->origin_y_m},
                               {"width", d.lidar->width},
                               {"height", d.lidar->height}}
                        : json(nullptr)},
      {"lidar_cells", json::binary(d.lidar ? to_le_bytes(d.lidar->cells) : std::vector<std::uint8_t>{})}};
  const std::vector<std::uint8_t> bytes = json::to_cbor(j);
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

FigureData load_figure_data(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FigureDataError(path.string() + ": cannot open (run octo_server with --figures first)");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json j;
  try {
    j = json::from_cbor(bytes);
  } catch (const json::exception& e) {
    throw FigureDataError(path.string() + ": not a figure data file: " + e.what());
  }
  const Reader r(path.string());
  if (r.get<std::string>(j, "format") != kFormat)
    throw FigureDataError(path.string() + ": key 'format' is not omni-figdata");
  if (const int v = r.get<int>(j, "version"); v != kVersion)
    throw FigureDataError(path.string() + ": key 'version': " + std::to_string(v) + " is not supported (expected 1)");
  FigureData d;
  d.run_name = r.get<std::string>(j, "run_name");
  d.source = r.get<std::string>(j, "source");
  d.d_mute_m = r.get<double>(j, "d_mute_m");
  const json& g = r.at(j, "grid", "");
  d.grid = {r.get<int>(g, "n_rows", "grid."), r.get<int>(g, "n_bins", "grid."), r.get<double>(g, "row_m", "grid."),
            r.get<double>(g, "bin_m", "grid.")};
  d.energy_v = r.array<float>(j, "energy_v");
  d.range_compensated = r.get<bool>(j, "range_compensated");
  d.ratio = r.array<float>(j, "ratio");
  d.doa_deg = r.array<float>(j, "doa_deg");
  const auto path_xy = r.array<double>(j, "path_xy");
  if (path_xy.size() % 2 != 0) throw FigureDataError(path.string() + ": key 'path_xy' holds an odd count");
  for (std::size_t i = 0; i + 1 < path_xy.size(); i += 2) d.path_xy.emplace_back(path_xy[i], path_xy[i + 1]);
  const json& s = r.at(j, "slice", "");
  d.slice.resolution_m = r.get<double>(s, "resolution_m", "slice.");
  d.slice.origin_x_m = r.get<double>(s, "origin_x_m", "slice.");
  d.slice.origin_y_m = r.get<double>(s, "origin_y_m", "slice.");
  d.slice.width = r.get<int>(s, "width", "slice.");
  d.slice.height = r.get<int>(s, "height", "slice.");
  d.slice.cells = r.array<std::int8_t>(j, "slice_cells");
  const auto occ_index = r.array<std::int32_t>(j, "occupied_ixy");
  const auto occ_value = r.array<float>(j, "occupied_v");
  if (occ_index.size() != 2 * occ_value.size())
    throw FigureDataError(path.string() + ": keys 'occupied_ixy' and 'occupied_v' differ in length");
  for (std::size_t i = 0; i < occ_value.size(); ++i)
    d.occupied.push_back({occ_index[2 * i], occ_index[2 * i + 1], occ_value[i]});
  const json& t = r.at(j, "truth", "");
  if (!t.is_null()) {
    if (!t.is_array()) throw FigureDataError(path.string() + ": key 'truth' must be null or an array");
    std::vector<TruthObject> objects;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string p = "truth[" + std::to_string(i) + "].";
      TruthObject o;
      o.name = r.get<std::string>(t[i], "name", p);
      o.kind = parse_kind(r.get<std::string>(t[i], "kind", p), path.string() + ": key '" + p + "kind'");
      o.material = r.get<std::string>(t[i], "material", p);
      o.center_xy = r.vec2(t[i], "center", p);
      o.radius_m = r.get<double>(t[i], "radius_m", p);
      o.a_xy = r.vec2(t[i], "a", p);
      o.b_xy = r.vec2(t[i], "b", p);
      o.z_min_m = r.get<double>(t[i], "z_min_m", p);
      o.z_max_m = r.get<double>(t[i], "z_max_m", p);
      objects.push_back(o);
    }
    d.truth = std::move(objects);
  }
  // Files written before the lidar overlay have no "lidar" key: no lidar map.
  if (j.contains("lidar") && !j["lidar"].is_null()) {
    const json& l = r.at(j, "lidar", "");
    SliceGrid g;
    g.resolution_m = r.get<double>(l, "resolution_m", "lidar.");
    g.origin_x_m = r.get<double>(l, "origin_x_m", "lidar.");
    g.origin_y_m = r.get<double>(l, "origin_y_m", "lidar.");
    g.width = r.get<int>(l, "width", "lidar.");
    g.height = r.get<int>(l, "height", "lidar.");
    g.cells = r.array<std::int8_t>(j, "lidar_cells");
    d.lidar = std::move(g);
  }
  validate_figure_data(d, path.string());
  return d;
}

}  // namespace omni
