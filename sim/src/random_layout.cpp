#include "sim/random_layout.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <random>
#include <sstream>
#include <vector>

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMinSeparation_m = 0.35;  // between object centres
constexpr double kWallClearance_m = 0.3;   // objects keep this to the wall, on the path's side
constexpr int kMaxTries = 400;             // rejection sampling per object
const OdometryNoise kDrift{0.005, 0.2};    // random walk per metre, as config/scenes/corridor_glass.yaml

// Uniform draws of our own, so that a seed gives the same layout with every standard library.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  int integer(int lo, int hi) { return std::min(hi, lo + static_cast<int>(uniform(0.0, hi - lo + 1))); }
  int sign() { return uniform(0.0, 1.0) < 0.5 ? -1 : 1; }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<std::size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  std::mt19937_64 rng_;
};

struct Round {  // a cylinder, bar or point in the layout's own frame
  std::string type, name, material;
  Vec2 p = Vec2::Zero();
  double radius_m = 0.0, z_min_m = 0.0, z_max_m = 0.0, rcs_m2 = 0.0;
};
struct Panel {
  std::string name, material;
  Vec2 a = Vec2::Zero(), b = Vec2::Zero();
  double z_max_m = 2.5;
};

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
  const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
  return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

// Objects placed so far and the rules every new one must keep.
class Placement {
 public:
  // viewpoint(p): where on the path p is seen from (nothing may hide it behind the wall);
  // off_path(p): whether p keeps clear of the robot's path.
  Placement(
      const Panel& panel, std::function<Vec2(const Vec2&)> viewpoint,
      std::function<bool(const Vec2&)> off_path = [](const Vec2&) { return true; })
      : panel_(panel), viewpoint_(std::move(viewpoint)), off_path_(std::move(off_path)) {}

  bool fits(const Vec2& p) const {
    if (!off_path_(p)) return false;
    if (distance_to_segment(p, panel_.a, panel_.b) < kWallClearance_m) return false;
    if (segments_cross(viewpoint_(p), p, panel_.a, panel_.b)) return false;  // behind the wall
    return std::all_of(rounds_.begin(), rounds_.end(),
                       [&](const Round& r) { return (r.p - p).norm() >= kMinSeparation_m; });
  }
  bool fits_all(const std::vector<Vec2>& ps) const {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (!fits(ps[i])) return false;
      for (std::size_t j = 0; j < i; ++j)
        if ((ps[i] - ps[j]).norm() < kMinSeparation_m) return false;
    }
    return true;
  }
  void add(Round r) { rounds_.push_back(std::move(r)); }
  const std::vector<Round>& rounds() const { return rounds_; }

 private:
  Panel panel_;
  std::function<Vec2(const Vec2&)> viewpoint_;
  std::function<bool(const Vec2&)> off_path_;
  std::vector<Round> rounds_;
};

using Sampler = std::function<Vec2(Draw&)>;

// A ground robot drives from (0, 0) to (length_m, 0): objects keep 0.3 m to that segment and
// 0.45 m beyond its end (those straight ahead are placed further on).
bool ground_off_path(const Vec2& p, double length_m) {
  if (p.x() > length_m + 0.45) return true;
  return distance_to_segment(p, Vec2::Zero(), Vec2(length_m, 0.0)) >= 0.3;
}

void place_can(Draw& draw, Placement& placed, const Sampler& where, int index) {
  for (int t = 0; t < kMaxTries; ++t) {
    const Vec2 p = where(draw);
    if (!placed.fits(p)) continue;
    placed.add({"cylinder", "can_" + std::to_string(index), "metal", p, 0.033, 0.0, draw.uniform(0.3, 0.6), 0.0});
    return;
  }
}

void place_pole(Draw& draw, Placement& placed, const Sampler& where, int index, double z_max_m) {
  for (int t = 0; t < kMaxTries; ++t) {
    const Vec2 p = where(draw);
    if (!placed.fits(p)) continue;
    placed.add({"cylinder", "pole_" + std::to_string(index), "metal", p, draw.uniform(0.02, 0.05), 0.0, z_max_m, 0.0});
    return;
  }
}

// A chair: four metal legs at the corners of a 0.4 m square, turned at random.
void place_chair(Draw& draw, Placement& placed, const Sampler& where, int index) {
  for (int t = 0; t < kMaxTries; ++t) {
    const Vec2 c = where(draw);
    const double yaw = draw.uniform(0.0, M_PI / 2);
    std::vector<Vec2> legs;
    for (int k = 0; k < 4; ++k) {
      const double a = yaw + M_PI / 4 + k * M_PI / 2;
      legs.push_back(c + 0.2 * std::sqrt(2.0) * Vec2(std::cos(a), std::sin(a)));
    }
    if (!placed.fits_all(legs)) continue;
    for (int k = 0; k < 4; ++k)
      placed.add({"bar", "chair_" + std::to_string(index) + "_leg_" + std::to_string(k + 1), "metal", legs[k], 0.012,
                  0.0, 0.45, 0.0});
    return;
  }
}

void place_point(Draw& draw, Placement& placed, const Sampler& where, int index) {
  for (int t = 0; t < kMaxTries; ++t) {
    const Vec2 p = where(draw);
    if (!placed.fits(p)) continue;
    const double z = draw.uniform(1.1, 1.4);
    placed.add({"point", "reflector_" + std::to_string(index), "metal", p, 0.0, z, z, 0.01});
    return;
  }
}

Panel panel_at(const std::string& name, const std::string& material, const Vec2& centre, double length_m,
               double angle_rad, double z_max_m) {
  const Vec2 half = 0.5 * length_m * Vec2(std::cos(angle_rad), std::sin(angle_rad));
  return {name, material, centre - half, centre + half, z_max_m};
}

// The layout frame -> world: a random placement and heading of the whole scene.
struct Frame2 {
  Vec2 origin = Vec2::Zero();
  double yaw_rad = 0.0;
  Vec2 operator()(const Vec2& p) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return origin + Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  }
};

class Writer {
 public:
  Writer(std::string name, const Frame2& frame) : frame_(frame) {
    out_ << std::setprecision(9) << "name: " << name << "\nobjects:\n";
  }
  void object(const Round& r) {
    const Vec2 p = frame_(r.p);
    out_ << "  - {type: " << r.type << ", name: " << r.name << ", x: " << p.x() << ", y: " << p.y();
    if (r.type == "point") {
      out_ << ", z: " << r.z_min_m << ", rcs_m2: " << r.rcs_m2 << "}\n";
    } else {
      out_ << ", radius_m: " << r.radius_m << ", z_min_m: " << r.z_min_m << ", z_max_m: " << r.z_max_m
           << ", material: " << r.material << "}\n";
    }
  }
  void wall(const Panel& w) {
    const Vec2 a = frame_(w.a), b = frame_(w.b);
    out_ << "  - {type: wall, name: " << w.name << ", from: [" << a.x() << ", " << a.y() << "], to: [" << b.x() << ", "
         << b.y() << "], z_min_m: 0.0, z_max_m: " << w.z_max_m << ", material: " << w.material << "}\n";
  }
  void start(const Vec2& p_layout, double heading_layout_rad, double z_m) {
    const Vec2 p = frame_(p_layout);
    out_ << "trajectory:\n  start: {x: " << p.x() << ", y: " << p.y() << ", z: " << z_m
         << ", yaw_deg: " << (heading_layout_rad + frame_.yaw_rad) / kDeg << "}\n  segments:\n";
  }
  void straight(double length_m, double speed_mps) {
    out_ << "    - {type: straight, length_m: " << length_m << ", speed_mps: " << speed_mps << "}\n";
  }
  void turn(double angle_deg, double dz_m) {
    out_ << "    - {type: turn, angle_deg: " << angle_deg << ", rate_deg_s: 30";
    if (dz_m != 0.0) out_ << ", dz_m: " << dz_m;
    out_ << "}\n";
  }
  void drift() {
    out_ << "odometry_noise: {translation_per_m: " << kDrift.translation_per_m
         << ", yaw_deg_per_m: " << kDrift.yaw_deg_per_m << "}\n";
  }
  void mounts(const std::vector<RadarMount>& ms) {
    out_ << "radar_mounts:\n";
    for (const RadarMount& m : ms)
      out_ << "  - {x: " << m.x << ", y: " << m.y << ", z: " << m.z << ", roll_deg: " << m.roll_deg
           << ", pitch_deg: " << m.pitch_deg << ", yaw_deg: " << m.yaw_deg << "}\n";
  }
  std::string text() const { return out_.str(); }

 private:
  Frame2 frame_;
  std::ostringstream out_;
};

Frame2 random_frame(Draw& draw) {
  return {Vec2(draw.uniform(-1.0, 1.0), draw.uniform(-1.0, 1.0)), draw.uniform(0.0, 2 * M_PI)};
}

const std::vector<std::string> kWallMaterials{"drywall", "glass", "wood", "metal"};

// Ground robot, one side-looking radar; layout frame: path along +x from the origin.
std::string side_layout(Draw& draw, std::uint64_t seed) {
  const Frame2 frame = random_frame(draw);
  const double length_m = draw.uniform(3.5, 5.0), speed = draw.uniform(0.1, 0.3);
  const int s = draw.sign();  // +1 looks left
  RadarMount mount{draw.uniform(-0.1, 0.2),
                   s * draw.uniform(0.0, 0.12),
                   draw.uniform(0.12, 0.3),
                   0.0,
                   0.0,
                   s * 90.0 + draw.uniform(-10.0, 10.0)};
  Panel wall;
  if (draw.chance(0.5)) {  // a long wall along the path
    wall = panel_at("wall", draw.pick(kWallMaterials), Vec2(0.5 * length_m, s * draw.uniform(2.0, 3.0)),
                    length_m + draw.uniform(0.5, 1.5), draw.uniform(-8.0, 8.0) * kDeg, 2.5);
  } else {  // a panel at a random angle
    wall = panel_at("panel", draw.pick(kWallMaterials),
                    Vec2(draw.uniform(0.8, length_m - 0.8), s * draw.uniform(1.8, 2.8)), draw.uniform(0.8, 2.0),
                    draw.uniform(-30.0, 30.0) * kDeg, 2.0);
  }
  Placement placed(
      wall, [length_m](const Vec2& p) { return Vec2(std::clamp(p.x(), 0.0, length_m), 0.0); },
      [length_m](const Vec2& p) { return ground_off_path(p, length_m); });
  const Sampler where = [&](Draw& d) { return Vec2(d.uniform(0.3, length_m - 0.3), s * d.uniform(0.4, 2.6)); };
  const int cans = draw.integer(2, 4), poles = draw.integer(0, 2), chairs = draw.integer(0, 1);
  for (int i = 0; i < chairs; ++i) place_chair(draw, placed, where, i + 1);
  for (int i = 0; i < cans; ++i) place_can(draw, placed, where, i + 1);
  for (int i = 0; i < poles; ++i) place_pole(draw, placed, where, i + 1, 2.0);

  Writer w("random_side2d_" + std::to_string(seed), frame);
  for (const Round& r : placed.rounds()) w.object(r);
  w.wall(wall);
  w.start(Vec2::Zero(), 0.0, 0.0);
  w.straight(length_m, speed);
  w.drift();
  w.mounts({mount});
  return w.text();
}

// Ground robot, one radar looking ahead; objects on both sides and straight ahead.
std::string forward_layout(Draw& draw, std::uint64_t seed) {
  const Frame2 frame = random_frame(draw);
  const double length_m = draw.uniform(3.0, 4.5), speed = draw.uniform(0.1, 0.3);
  RadarMount mount{draw.uniform(0.1, 0.25),  draw.uniform(-0.08, 0.08), draw.uniform(0.12, 0.3), 0.0, 0.0,
                   draw.uniform(-10.0, 10.0)};
  Panel wall;
  if (draw.chance(0.5)) {
    // A wall beside the path, converging on it ahead at 20-45 deg: a wall parallel to the path
    // echoes only at 90 deg to the travel, outside a forward radar's field of view.
    const int side = draw.sign();
    const double angle = draw.uniform(20.0, 45.0) * kDeg, u = length_m + draw.uniform(0.0, 1.0);
    const double w = side * draw.uniform(1.6, 2.2), length = draw.uniform(1.5, 3.0);
    const Vec2 near_end(u, w), dir(-std::cos(angle), side * std::sin(angle));  // from near_end back, outwards
    wall = {"wall", draw.pick(kWallMaterials), near_end, near_end + length * dir, 2.0};
  } else {  // a panel across the path, ahead
    wall =
        panel_at("panel", draw.pick(kWallMaterials), Vec2(length_m + draw.uniform(1.8, 2.8), draw.uniform(-0.5, 0.5)),
                 draw.uniform(0.8, 1.6), (90.0 + draw.uniform(-30.0, 30.0)) * kDeg, 2.0);
  }
  Placement placed(
      wall, [length_m](const Vec2& p) { return Vec2(std::clamp(p.x(), 0.0, length_m), 0.0); },
      [length_m](const Vec2& p) { return ground_off_path(p, length_m); });
  const Sampler ahead = [&](Draw& d) { return Vec2(length_m + d.uniform(0.5, 2.0), d.uniform(-0.3, 0.3)); };
  const Sampler beside = [&](Draw& d) { return Vec2(d.uniform(0.6, length_m + 1.5), d.sign() * d.uniform(0.3, 1.5)); };
  int cans = 0, poles = 0;
  const int n_ahead = draw.integer(1, 2);
  for (int i = 0; i < n_ahead; ++i) {
    if (draw.chance(0.5))
      place_can(draw, placed, ahead, ++cans);
    else
      place_pole(draw, placed, ahead, ++poles, 1.5);
  }
  if (draw.chance(0.5)) place_chair(draw, placed, beside, 1);
  const int n_beside = draw.integer(3, 5);
  for (int i = 0; i < n_beside; ++i) {
    if (draw.chance(0.7))
      place_can(draw, placed, beside, ++cans);
    else
      place_pole(draw, placed, beside, ++poles, 1.5);
  }

  Writer w("random_forward2d_" + std::to_string(seed), frame);
  for (const Round& r : placed.rounds()) w.object(r);
  w.wall(wall);
  w.start(Vec2::Zero(), 0.0, 0.0);
  w.straight(length_m, speed);
  w.drift();
  w.mounts({mount});
  return w.text();
}

// A drone's triangle about the layout origin (inradius r), its radar side s facing inside:
// counter-clockwise for a left-looking radar, clockwise for a right-looking one.
void triangle(Writer& w, double r, int s, double speed, const std::vector<double>& heights) {
  w.start(Vec2(-std::sqrt(3.0) * r, -s * r), 0.0, heights[0]);
  for (int pass = 0; pass < 3; ++pass) {
    w.straight(2.0 * std::sqrt(3.0) * r, speed);
    if (pass < 2)
      w.turn(s * 120.0, heights[static_cast<std::size_t>(pass) + 1] - heights[static_cast<std::size_t>(pass)]);
  }
}

std::string ring_layout(Draw& draw, std::uint64_t seed) {
  const Frame2 frame = random_frame(draw);
  const double r = draw.uniform(1.6, 2.2), speed = draw.uniform(0.1, 0.3);
  const int s = draw.sign();
  std::vector<double> heights{draw.uniform(0.8, 1.0), draw.uniform(1.3, 1.5), draw.uniform(1.8, 2.0)};
  for (int i = 2; i > 0; --i)
    std::swap(heights[static_cast<std::size_t>(i)], heights[static_cast<std::size_t>(draw.integer(0, i))]);
  RadarMount mount{draw.uniform(-0.05, 0.05),         s * draw.uniform(0.02, 0.08), draw.uniform(-0.08, 0.0), 0.0, 0.0,
                   s * 90.0 + draw.uniform(-5.0, 5.0)};
  const double inner = r - 0.5;
  const double a = draw.uniform(0.0, 2 * M_PI), rho = draw.uniform(0.0, inner - 0.8);
  const Panel wall =
      panel_at("panel", draw.pick(std::vector<std::string>{"drywall", "wood", "metal"}),
               rho * Vec2(std::cos(a), std::sin(a)), draw.uniform(0.8, 1.5), draw.uniform(0.0, M_PI), 2.6);
  Placement placed(wall, [](const Vec2&) { return Vec2(1e3, 1e3); });  // seen from every side
  const Sampler where = [&](Draw& d) {
    const double phi = d.uniform(0.0, 2 * M_PI), q = inner * std::sqrt(d.uniform(0.0, 1.0));
    return Vec2(q * std::cos(phi), q * std::sin(phi));
  };
  const int poles = draw.integer(3, 4);
  for (int i = 0; i < poles; ++i) place_pole(draw, placed, where, i + 1, 2.6);
  if (draw.chance(0.5)) {
    for (int t = 0; t < kMaxTries; ++t) {
      const Vec2 p = where(draw);
      if (!placed.fits(p)) continue;
      placed.add({"cylinder", "bollard", "metal", p, 0.06, 0.0, 1.0, 0.0});
      break;
    }
  }
  Writer w("random_ring3d_" + std::to_string(seed), frame);
  for (const Round& o : placed.rounds()) w.object(o);
  w.wall(wall);
  triangle(w, r, s, speed, heights);
  w.drift();
  w.mounts({mount});
  return w.text();
}

std::string two_sensor_layout(Draw& draw, std::uint64_t seed) {
  const Frame2 frame = random_frame(draw);
  const double r = draw.uniform(1.6, 2.0), speed = draw.uniform(0.1, 0.3);
  const int s = draw.sign();
  const std::vector<double> heights{draw.uniform(1.2, 1.4), draw.uniform(1.2, 1.4), draw.uniform(1.2, 1.4)};
  const double x = draw.uniform(-0.03, 0.03), y = s * draw.uniform(0.03, 0.07), yaw = s * 90.0;
  const RadarMount upper{x, y, draw.uniform(0.2, 0.3), 0.0, 8.0, yaw};
  const RadarMount lower{x, y, -draw.uniform(0.2, 0.3), 0.0, -8.0, yaw};
  const double inner = r - 0.5;
  const double a = draw.uniform(0.0, 2 * M_PI), rho = draw.uniform(0.0, inner - 0.7);
  const Panel wall =
      panel_at("panel", draw.pick(std::vector<std::string>{"drywall", "wood", "metal"}),
               rho * Vec2(std::cos(a), std::sin(a)), draw.uniform(0.8, 1.4), draw.uniform(0.0, M_PI), 2.5);
  Placement placed(wall, [](const Vec2&) { return Vec2(1e3, 1e3); });
  const Sampler where = [&](Draw& d) {
    const double phi = d.uniform(0.0, 2 * M_PI), q = inner * std::sqrt(d.uniform(0.0, 1.0));
    return Vec2(q * std::cos(phi), q * std::sin(phi));
  };
  const int poles = draw.integer(2, 3), points = draw.integer(2, 3);
  for (int i = 0; i < poles; ++i) place_pole(draw, placed, where, i + 1, 2.5);
  for (int i = 0; i < points; ++i) place_point(draw, placed, where, i + 1);
  Writer w("random_two_sensor3d_" + std::to_string(seed), frame);
  for (const Round& o : placed.rounds()) w.object(o);
  w.wall(wall);
  triangle(w, r, s, speed, heights);
  w.drift();
  w.mounts({upper, lower});
  return w.text();
}

}  // namespace

std::string_view layout_geometry_name(LayoutGeometry geometry) {
  switch (geometry) {
    case LayoutGeometry::Side:
      return "side2d";
    case LayoutGeometry::Forward:
      return "forward2d";
    case LayoutGeometry::Ring:
      return "ring3d";
    case LayoutGeometry::TwoSensor:
      return "two_sensor3d";
  }
  return "?";
}

RandomLayout random_layout(LayoutGeometry geometry, std::uint64_t seed) {
  // Each geometry draws from its own stream, so seed 3 of one does not mirror seed 3 of another.
  Draw draw(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(geometry) + 1);
  RandomLayout layout;
  switch (geometry) {
    case LayoutGeometry::Side:
      layout.yaml = side_layout(draw, seed);
      break;
    case LayoutGeometry::Forward:
      layout.yaml = forward_layout(draw, seed);
      break;
    case LayoutGeometry::Ring:
      layout.yaml = ring_layout(draw, seed);
      break;
    case LayoutGeometry::TwoSensor:
      layout.yaml = two_sensor_layout(draw, seed);
      break;
  }
  const std::string name = "random_" + std::string(layout_geometry_name(geometry)) + "_" + std::to_string(seed);
  layout.scene = parse_scene_text(layout.yaml, name);
  layout.scene.path = name;
  return layout;
}

}  // namespace omni
