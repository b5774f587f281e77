#include "scene_keys.hpp"

#include <stdexcept>
#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "sim/materials.hpp"

namespace omni {

namespace {

using Segment = TrajectorySegment;
const KeyRange kPositive = key_range::above(0);

OptionKey<SceneObject> material_key() {
  return keys::custom<SceneObject>(
      "material", "string",
      [](SceneObject& o, const std::string& name, const auto&) {
        if (!find_material(name))
          throw std::invalid_argument("unknown material '" + name + "' (known: " + material_names() + ")");
        o.material = name;
      },
      [](const SceneObject& o) { return o.material; }, "one of sim/materials.hpp (default metal)");
}

OptionKey<SceneObject> name_key() {
  return keys::text<SceneObject>("name", OMNI_KEY_FIELD(name), "default <type>_<index>");
}
OptionKey<SceneObject> type_key() {
  return keys::required(keys::node<SceneObject>("type", "cylinder | bar | wall | point"));
}

// A point [x, y] into `member`.
OptionKey<SceneObject> xy_key(std::string path, Vec2 TruthObject::*member, std::string help) {
  KeyInfo info = keys::info(std::move(path), KeyKind::NumberList, "[x, y]", std::move(help));
  info.list_size = 2;
  return {std::move(info),
          [member](SceneObject& o, const KeyValue& v, const auto&) {
            const auto& xy = std::get<std::vector<double>>(v);
            o.*member = Vec2(xy[0], xy[1]);
          },
          [member](const SceneObject& o) {
            return "[" + format_key_number((o.*member).x()) + ", " + format_key_number((o.*member).y()) + "]";
          },
          [](const SceneObject&) { return std::optional<std::string>(); }};
}

template <class T>
OptionKey<T> req(OptionKey<T> k) {
  return keys::required(std::move(k));
}

}  // namespace

const OptionKeys<Scene>& scene_root_keys() {
  static const OptionKeys<Scene> table = {
      keys::text<Scene>("name", OMNI_KEY_FIELD(name), "scene name (default: the file name without extension)"),
      req(keys::node<Scene>("objects", "list of objects")),
      req(keys::node<Scene>("trajectory", "the base's path")),
      keys::node<Scene>("odometry_noise", "random walk of the odometry"),
      keys::node<Scene>("radar_mount", "the true mount of sensor 0"),
      keys::node<Scene>("radar_mounts", "the true mount of every sensor"),
  };
  return table;
}

const OptionKeys<SceneObject>& round_object_keys() {
  static const OptionKeys<SceneObject> table = {
      type_key(),
      name_key(),
      req(keys::number<SceneObject>("x", OMNI_KEY_FIELD(center_xy.x()), key_range::any(), "centre, world x (m)")),
      req(keys::number<SceneObject>("y", OMNI_KEY_FIELD(center_xy.y()), key_range::any(), "centre, world y (m)")),
      req(keys::number<SceneObject>("radius_m", OMNI_KEY_FIELD(radius_m), kPositive, "radius (m)")),
      keys::number<SceneObject>("z_min_m", OMNI_KEY_FIELD(z_min_m), key_range::any(), "bottom (m)"),
      req(keys::number<SceneObject>("z_max_m", OMNI_KEY_FIELD(z_max_m), key_range::any(), "top (m)")),
      material_key(),
  };
  return table;
}

const OptionKeys<SceneObject>& wall_object_keys() {
  static const OptionKeys<SceneObject> table = {
      type_key(),
      name_key(),
      req(xy_key("from", &TruthObject::a_xy, "one end (m)")),
      req(xy_key("to", &TruthObject::b_xy, "other end (m)")),
      keys::number<SceneObject>("z_min_m", OMNI_KEY_FIELD(z_min_m), key_range::any(), "bottom (m)"),
      req(keys::number<SceneObject>("z_max_m", OMNI_KEY_FIELD(z_max_m), key_range::any(), "top (m)")),
      material_key(),
  };
  return table;
}

const OptionKeys<SceneObject>& point_object_keys() {
  static const OptionKeys<SceneObject> table = {
      type_key(),
      name_key(),
      req(keys::number<SceneObject>("x", OMNI_KEY_FIELD(center_xy.x()), key_range::any(), "world x (m)")),
      req(keys::number<SceneObject>("y", OMNI_KEY_FIELD(center_xy.y()), key_range::any(), "world y (m)")),
      req(keys::number<SceneObject>("z", OMNI_KEY_FIELD(z_min_m), key_range::any(), "world z (m)")),
      req(keys::number<SceneObject>("rcs_m2", OMNI_KEY_FIELD(rcs_m2), kPositive,
                                    "metal-equivalent cross-section (m^2)")),
      material_key(),
  };
  return table;
}

const OptionKeys<TrajectorySpec>& trajectory_keys() {
  static const OptionKeys<TrajectorySpec> table = {
      keys::node<TrajectorySpec>("start", "start pose"),
      req(keys::node<TrajectorySpec>("segments", "at least one segment")),
  };
  return table;
}

const OptionKeys<TrajectoryStart>& trajectory_start_keys() {
  static const OptionKeys<TrajectoryStart> table = {
      keys::number<TrajectoryStart>("x", OMNI_KEY_FIELD(x), key_range::any(), "world x (m)"),
      keys::number<TrajectoryStart>("y", OMNI_KEY_FIELD(y), key_range::any(), "world y (m)"),
      keys::number<TrajectoryStart>("z", OMNI_KEY_FIELD(z), key_range::any(), "world z (m)"),
      keys::number<TrajectoryStart>("yaw_deg", OMNI_KEY_FIELD(yaw_deg), key_range::any(), "heading (deg)"),
  };
  return table;
}

const OptionKeys<Segment>& segment_keys(Segment::Kind kind) {
  const auto type = keys::required(keys::node<Segment>("type", "straight | arc | turn | climb | hover"));
  const auto length = req(keys::number<Segment>("length_m", OMNI_KEY_FIELD(length_m), kPositive, "path length (m)"));
  const auto radius = req(keys::number<Segment>("radius_m", OMNI_KEY_FIELD(radius_m), kPositive, "radius (m)"));
  const auto angle = req(keys::number<Segment>("angle_deg", OMNI_KEY_FIELD(angle_deg), key_range::any(),
                                               "heading change, non-zero (deg)"));
  const auto speed = req(keys::number<Segment>("speed_mps", OMNI_KEY_FIELD(speed_mps), kPositive, "speed (m/s)"));
  const auto rate = req(keys::number<Segment>("rate_deg_s", OMNI_KEY_FIELD(rate_deg_s), kPositive, "yaw rate (deg/s)"));
  const auto climb =
      keys::number<Segment>("climb_mps", OMNI_KEY_FIELD(climb_mps), key_range::any(), "vertical speed (m/s)");
  const auto dz = keys::number<Segment>("dz_m", OMNI_KEY_FIELD(dz_m), key_range::any(), "height change (m)");
  const auto duration = req(keys::number<Segment>("duration_s", OMNI_KEY_FIELD(duration_s), kPositive, "time (s)"));
  static const OptionKeys<Segment> straight = {type, length, speed, climb, dz};
  static const OptionKeys<Segment> arc = {type, radius, angle, speed, climb, dz};
  static const OptionKeys<Segment> turn = {type, angle, rate, climb, dz};
  static const OptionKeys<Segment> climb_only = {type, keys::required(dz), speed};
  static const OptionKeys<Segment> hover = {type, duration};
  switch (kind) {
    case Segment::Kind::Straight:
      return straight;
    case Segment::Kind::Arc:
      return arc;
    case Segment::Kind::Turn:
      return turn;
    case Segment::Kind::Climb:
      return climb_only;
    case Segment::Kind::Hover:
      break;
  }
  return hover;
}

const OptionKeys<OdometryNoise>& odometry_noise_keys() {
  static const OptionKeys<OdometryNoise> table = {
      keys::number<OdometryNoise>("translation_per_m", OMNI_KEY_FIELD(translation_per_m), key_range::at_least(0),
                                  "std-dev per metre (m)"),
      keys::number<OdometryNoise>("yaw_deg_per_m", OMNI_KEY_FIELD(yaw_deg_per_m), key_range::at_least(0),
                                  "std-dev per metre (deg)"),
  };
  return table;
}

}  // namespace omni
