// Scene YAML -> Scene (format in sim/scene.hpp). Every failure names the file and the key path.
#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "sim/materials.hpp"
#include "sim/scene.hpp"
#include "yaml_fields.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

double positive(const MapReader& r, const char* key) {
  const double v = r.number(key);
  if (!(v > 0.0)) r.fail(key, "must be > 0 (got " + format_number(v) + ")");
  return v;
}

double non_negative_or_zero(const MapReader& r, const char* key) {
  const double v = r.number_or(key, 0.0);
  if (v < 0.0) r.fail(key, "must be >= 0 (got " + format_number(v) + ")");
  return v;
}

double non_zero(const MapReader& r, const char* key) {
  const double v = r.number(key);
  if (v == 0.0) r.fail(key, "must be non-zero");
  return v;
}

void read_material(const MapReader& r, SceneObject& obj) {
  obj.material = r.text_or("material", "metal");
  if (!find_material(obj.material)) {
    r.fail("material", "unknown material '" + obj.material + "' (known: " + material_names() + ")");
  }
}

void read_height(const MapReader& r, SceneObject& obj) {
  obj.z_min_m = r.number_or("z_min_m", 0.0);
  obj.z_max_m = r.number("z_max_m");
  if (!(obj.z_max_m > obj.z_min_m)) {
    r.fail("z_max_m", "must be > z_min_m (got " + format_number(obj.z_max_m) + " <= " +
                          format_number(obj.z_min_m) + ")");
  }
}

SceneObject parse_object(const YAML::Node& node, const std::string& file, std::size_t index) {
  const std::string path = "objects[" + std::to_string(index) + "]";
  if (!node.IsMap()) scene_fail(file, path, "must be a map of keys");
  const YAML::Node type_node = node["type"];
  if (!type_node) scene_fail(file, path + ".type", "missing required key");
  const std::string type = type_node.IsScalar() ? type_node.Scalar() : "";
  SceneObject obj;
  if (type == "cylinder" || type == "bar") {
    const MapReader r(node, file, path,
                      {"type", "name", "x", "y", "radius_m", "z_min_m", "z_max_m", "material"});
    obj.kind = type == "bar" ? ObjectKind::Bar : ObjectKind::Cylinder;
    obj.center_xy = Vec2(r.number("x"), r.number("y"));
    obj.radius_m = positive(r, "radius_m");
    read_height(r, obj);
    read_material(r, obj);
    obj.name = r.text_or("name", type + "_" + std::to_string(index));
  } else if (type == "wall") {
    const MapReader r(node, file, path, {"type", "name", "from", "to", "z_min_m", "z_max_m",
                                         "material"});
    obj.kind = ObjectKind::Wall;
    obj.a_xy = r.xy("from");
    obj.b_xy = r.xy("to");
    if ((obj.b_xy - obj.a_xy).norm() <= 0.0) r.fail("to", "must differ from 'from'");
    obj.center_xy = 0.5 * (obj.a_xy + obj.b_xy);
    read_height(r, obj);
    read_material(r, obj);
    obj.name = r.text_or("name", type + "_" + std::to_string(index));
  } else if (type == "point") {
    const MapReader r(node, file, path, {"type", "name", "x", "y", "z", "rcs_m2", "material"});
    obj.kind = ObjectKind::Point;
    obj.center_xy = Vec2(r.number("x"), r.number("y"));
    obj.z_min_m = obj.z_max_m = r.number("z");
    obj.rcs_m2 = positive(r, "rcs_m2");
    read_material(r, obj);
    obj.name = r.text_or("name", type + "_" + std::to_string(index));
  } else {
    scene_fail(file, path + ".type",
               "unknown object type '" + type + "' (known: cylinder, bar, wall, point)");
  }
  return obj;
}

// Optional vertical motion of a straight, arc or turn: climb_mps or dz_m, not both.
void read_climb(const MapReader& r, TrajectorySegment& s) {
  if (r.has("climb_mps") && r.has("dz_m")) r.fail("dz_m", "give climb_mps or dz_m, not both");
  s.climb_mps = r.number_or("climb_mps", 0.0);
  s.dz_m = r.number_or("dz_m", 0.0);
}

TrajectorySegment parse_segment(const YAML::Node& node, const std::string& file,
                                const std::string& path) {
  if (!node.IsMap()) scene_fail(file, path, "must be a map of keys");
  const YAML::Node type_node = node["type"];
  if (!type_node) scene_fail(file, path + ".type", "missing required key");
  const std::string type = type_node.IsScalar() ? type_node.Scalar() : "";
  TrajectorySegment s;
  if (type == "straight") {
    const MapReader r(node, file, path, {"type", "length_m", "speed_mps", "climb_mps", "dz_m"});
    s.kind = TrajectorySegment::Kind::Straight;
    s.length_m = positive(r, "length_m");
    s.speed_mps = positive(r, "speed_mps");
    read_climb(r, s);
  } else if (type == "arc") {
    const MapReader r(node, file, path,
                      {"type", "radius_m", "angle_deg", "speed_mps", "climb_mps", "dz_m"});
    s.kind = TrajectorySegment::Kind::Arc;
    s.radius_m = positive(r, "radius_m");
    s.angle_deg = non_zero(r, "angle_deg");
    s.speed_mps = positive(r, "speed_mps");
    read_climb(r, s);
  } else if (type == "turn") {
    const MapReader r(node, file, path, {"type", "angle_deg", "rate_deg_s", "climb_mps", "dz_m"});
    s.kind = TrajectorySegment::Kind::Turn;
    s.angle_deg = non_zero(r, "angle_deg");
    s.rate_deg_s = positive(r, "rate_deg_s");
    read_climb(r, s);
  } else if (type == "climb") {
    const MapReader r(node, file, path, {"type", "dz_m", "speed_mps"});
    s.kind = TrajectorySegment::Kind::Climb;
    s.dz_m = non_zero(r, "dz_m");
    s.speed_mps = positive(r, "speed_mps");
  } else if (type == "hover") {
    const MapReader r(node, file, path, {"type", "duration_s"});
    s.kind = TrajectorySegment::Kind::Hover;
    s.duration_s = positive(r, "duration_s");
  } else {
    scene_fail(file, path + ".type", "unknown segment type '" + type +
                                         "' (known: straight, arc, turn, climb, hover)");
  }
  return s;
}

TrajectorySpec parse_trajectory(const MapReader& parent, const std::string& file) {
  const MapReader r(parent.child("trajectory"), file, "trajectory", {"start", "segments"});
  TrajectorySpec spec;
  if (r.has("start")) {
    const MapReader s(r.child("start"), file, "trajectory.start", {"x", "y", "z", "yaw_deg"});
    spec.start = {s.number_or("x", 0.0), s.number_or("y", 0.0), s.number_or("yaw_deg", 0.0) * kDeg};
    spec.start_z_m = s.number_or("z", 0.0);
  }
  const YAML::Node segments = r.child("segments");
  if (!segments) r.fail("segments", "missing required key");
  if (!segments.IsSequence() || segments.size() == 0) {
    r.fail("segments", "must be a non-empty list (a zero-length trajectory cannot be driven)");
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    spec.segments.push_back(
        parse_segment(segments[i], file, "trajectory.segments[" + std::to_string(i) + "]"));
  }
  return spec;
}

RadarMount parse_mount(const YAML::Node& node, const std::string& file, const std::string& path) {
  const MapReader r(node, file, path,
                    {"x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg", "inverted"});
  RadarMount m;
  m.x = r.number_or("x", 0.0);
  m.y = r.number_or("y", 0.0);
  m.z = r.number_or("z", 0.0);
  m.roll_deg = r.number_or("roll_deg", 0.0);
  m.pitch_deg = r.number_or("pitch_deg", 0.0);
  m.yaw_deg = r.number_or("yaw_deg", 0.0);
  m.inverted = r.flag_or("inverted", false);
  return m;
}

}  // namespace

Scene parse_scene(const YAML::Node& root, const std::string& name_for_errors) {
  const std::string& file = name_for_errors;
  const MapReader r(root, file, "",
                    {"name", "objects", "trajectory", "odometry_noise", "radar_mount",
                     "radar_mounts"});
  Scene scene;
  scene.name = r.text_or("name", std::filesystem::path(file).stem().string());
  const YAML::Node objects = r.child("objects");
  if (!objects) r.fail("objects", "missing required key");
  if (!objects.IsSequence()) r.fail("objects", "must be a list");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    scene.objects.push_back(parse_object(objects[i], file, i));
  }
  if (!r.has("trajectory")) r.fail("trajectory", "missing required key");
  scene.trajectory = parse_trajectory(r, file);
  if (r.has("odometry_noise")) {
    const MapReader n(r.child("odometry_noise"), file, "odometry_noise",
                      {"translation_per_m", "yaw_deg_per_m"});
    scene.odometry_noise = OdometryNoise{non_negative_or_zero(n, "translation_per_m"),
                                         non_negative_or_zero(n, "yaw_deg_per_m")};
  }
  if (r.has("radar_mount")) {
    scene.radar_mount = parse_mount(r.child("radar_mount"), file, "radar_mount");
  }
  if (r.has("radar_mounts")) {
    if (r.has("radar_mount")) r.fail("radar_mounts", "give radar_mount or radar_mounts, not both");
    const YAML::Node mounts = r.child("radar_mounts");
    if (!mounts.IsSequence() || mounts.size() == 0) {
      r.fail("radar_mounts", "must be a non-empty list of mounts");
    }
    for (std::size_t i = 0; i < mounts.size(); ++i) {
      scene.radar_mounts.push_back(
          parse_mount(mounts[i], file, "radar_mounts[" + std::to_string(i) + "]"));
    }
  }
  return scene;
}

Scene parse_scene_text(const std::string& yaml_text, const std::string& name_for_errors) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    scene_fail(name_for_errors, "", "YAML syntax error: " + e.msg + " (line " +
                                        std::to_string(e.mark.line + 1) + ")");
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
    scene_fail(path, "", "YAML syntax error: " + e.msg + " (line " +
                             std::to_string(e.mark.line + 1) + ")");
  }
  Scene scene = parse_scene(root, path);
  scene.path = path;
  return scene;
}

}  // namespace omni
