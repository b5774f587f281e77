// Scene YAML -> Scene (format in sim/scene.hpp), every map read through the YAML key engine
// against the tables of scene_keys.hpp. Every failure names the file and the key path.
#include <filesystem>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "radar_io/config/yaml_keys.hpp"
#include "radar_io/core/radar_option_keys.hpp"
#include "scene_keys.hpp"
#include "sim/scene.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Throws SceneError "file: key_path: message"; key_path "" reads as "(root)".
[[noreturn]] void scene_fail(const std::string& file, const std::string& key_path, const std::string& message) {
  throw SceneError(file + ": " + (key_path.empty() ? "(root)" : key_path) + ": " + message);
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

KeySource at(const std::string& file, const std::string& where) {
  return {file, where, Syntax::Yaml};
}

// The text of the required "type" tag of the map `node` at `path`.
std::string type_of(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (!node.IsMap()) scene_fail(file, path, "must be a map of keys");
  const YAML::Node type = node["type"];
  if (!type) scene_fail(file, path + ".type", "missing required key");
  return type.IsScalar() ? type.Scalar() : "";
}

void check_height(const SceneObject& obj, const std::string& file, const std::string& path) {
  if (!(obj.z_max_m > obj.z_min_m))
    scene_fail(file, path + ".z_max_m",
               "must be > z_min_m (got " + format_number(obj.z_max_m) + " <= " + format_number(obj.z_min_m) + ")");
}

SceneObject parse_object(const YAML::Node& node, const std::string& file, std::size_t index) {
  const std::string path = "objects[" + std::to_string(index) + "]";
  const std::string type = type_of(node, file, path);
  SceneObject obj;
  obj.name = type + "_" + std::to_string(index);
  obj.material = "metal";
  if (type == "cylinder" || type == "bar") {
    read_map(node, round_object_keys(), at(file, path), obj);
    obj.kind = type == "bar" ? ObjectKind::Bar : ObjectKind::Cylinder;
    check_height(obj, file, path);
  } else if (type == "wall") {
    read_map(node, wall_object_keys(), at(file, path), obj);
    obj.kind = ObjectKind::Wall;
    if ((obj.b_xy - obj.a_xy).norm() <= 0.0) scene_fail(file, path + ".to", "must differ from 'from'");
    obj.center_xy = 0.5 * (obj.a_xy + obj.b_xy);
    check_height(obj, file, path);
  } else if (type == "point") {
    read_map(node, point_object_keys(), at(file, path), obj);
    obj.kind = ObjectKind::Point;
    obj.z_max_m = obj.z_min_m;
  } else {
    scene_fail(file, path + ".type", "unknown object type '" + type + "' (known: cylinder, bar, wall, point)");
  }
  return obj;
}

TrajectorySegment parse_segment(const YAML::Node& node, const std::string& file, const std::string& path) {
  using Kind = TrajectorySegment::Kind;
  const std::string type = type_of(node, file, path);
  TrajectorySegment s;
  if (type == "straight")
    s.kind = Kind::Straight;
  else if (type == "arc")
    s.kind = Kind::Arc;
  else if (type == "turn")
    s.kind = Kind::Turn;
  else if (type == "climb")
    s.kind = Kind::Climb;
  else if (type == "hover")
    s.kind = Kind::Hover;
  else
    scene_fail(file, path + ".type", "unknown segment type '" + type + "' (known: straight, arc, turn, climb, hover)");
  const Given given = read_map(node, segment_keys(s.kind), at(file, path), s);
  // Optional vertical motion of a straight, arc or turn: climb_mps or dz_m, not both.
  if (s.kind != Kind::Climb && given.count("climb_mps") && given.count("dz_m"))
    scene_fail(file, path + ".dz_m", "give climb_mps or dz_m, not both");
  if ((s.kind == Kind::Arc || s.kind == Kind::Turn) && s.angle_deg == 0.0)
    scene_fail(file, path + ".angle_deg", "must be non-zero");
  if (s.kind == Kind::Climb && s.dz_m == 0.0) scene_fail(file, path + ".dz_m", "must be non-zero");
  return s;
}

TrajectorySpec parse_trajectory(const YAML::Node& node, const std::string& file) {
  TrajectorySpec spec;
  const Given given = read_map(node, trajectory_keys(), at(file, "trajectory"), spec);
  if (const auto start = given.find("start"); start != given.end()) {
    TrajectoryStart s;
    read_map(start->second.node, trajectory_start_keys(), at(file, "trajectory.start"), s);
    spec.start = {s.x, s.y, s.yaw_deg * kDeg};
    spec.start_z_m = s.z;
  }
  const YAML::Node segments = given.at("segments").node;
  if (!segments.IsSequence() || segments.size() == 0)
    scene_fail(file, "trajectory.segments", "must be a non-empty list (a zero-length trajectory cannot be driven)");
  for (std::size_t i = 0; i < segments.size(); ++i)
    spec.segments.push_back(parse_segment(segments[i], file, "trajectory.segments[" + std::to_string(i) + "]"));
  return spec;
}

RadarMount parse_mount(const YAML::Node& node, const std::string& file, const std::string& path) {
  RadarMount m;
  read_map(node, radar_mount_option_keys(), at(file, path), m);
  return m;
}

Scene parse_root(const YAML::Node& root, const std::string& file) {
  Scene scene;
  scene.name = std::filesystem::path(file).stem().string();
  const Given given = read_map(root, scene_root_keys(), at(file, ""), scene);
  const YAML::Node objects = given.at("objects").node;
  if (!objects.IsSequence()) scene_fail(file, "objects", "must be a list");
  for (std::size_t i = 0; i < objects.size(); ++i) scene.objects.push_back(parse_object(objects[i], file, i));
  scene.trajectory = parse_trajectory(given.at("trajectory").node, file);
  if (const auto noise = given.find("odometry_noise"); noise != given.end()) {
    OdometryNoise n;
    read_map(noise->second.node, odometry_noise_keys(), at(file, "odometry_noise"), n);
    scene.odometry_noise = n;
  }
  const auto mount = given.find("radar_mount");
  if (mount != given.end()) scene.radar_mount = parse_mount(mount->second.node, file, "radar_mount");
  if (const auto mounts = given.find("radar_mounts"); mounts != given.end()) {
    if (mount != given.end()) scene_fail(file, "radar_mounts", "give radar_mount or radar_mounts, not both");
    const YAML::Node list = mounts->second.node;
    if (!list.IsSequence() || list.size() == 0) scene_fail(file, "radar_mounts", "must be a non-empty list of mounts");
    for (std::size_t i = 0; i < list.size(); ++i)
      scene.radar_mounts.push_back(parse_mount(list[i], file, "radar_mounts[" + std::to_string(i) + "]"));
  }
  return scene;
}

}  // namespace

Scene parse_scene(const YAML::Node& root, const std::string& name_for_errors) {
  try {
    return parse_root(root, name_for_errors);
  } catch (const KeyError& e) {
    scene_fail(e.file(), e.key(), e.message());
  }
}

Scene parse_scene_text(const std::string& yaml_text, const std::string& name_for_errors) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    scene_fail(name_for_errors, "", "YAML syntax error: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  return parse_scene(root, name_for_errors);
}

Scene load_scene(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SceneError(path + ": cannot open the scene file");
  } catch (const YAML::Exception& e) {
    scene_fail(path, "", "YAML syntax error: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  Scene scene = parse_scene(root, path);
  scene.path = path;
  return scene;
}

}  // namespace omni
