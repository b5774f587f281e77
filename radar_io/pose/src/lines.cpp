#include "radar_io/pose/lines.hpp"

#include <charconv>
#include <cmath>
#include <vector>

namespace omni {
namespace {

constexpr const char* kFieldNames[] = {"stamp", "frame", "x",  "y",  "z",  "qx", "qy", "qz",
                                       "qw",    "vx",    "vy", "vz", "wx", "wy", "wz"};

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool to_double(std::string_view s, double& v) {
  if (s.starts_with('+')) s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

void append_number(std::string& out, double v) {
  char buf[32];
  out += ' ';
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

}  // namespace

PoseLineResult parse_pose_line(std::string_view line) {
  if (line.ends_with('\r')) line.remove_suffix(1);
  const std::vector<std::string_view> f = split_fields(line);
  if (f.empty() || f[0].starts_with('#')) return {};
  if (f.size() != 9 && f.size() != 15)
    return {std::nullopt,
            std::to_string(f.size()) + " fields (9: stamp frame x y z qx qy qz qw, or 15 with the twist)"};
  double v[15] = {};
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i == 1) continue;
    if (!to_double(f[i], v[i]))
      return {std::nullopt,
              std::string("field ") + kFieldNames[i] + ": '" + std::string(f[i]) + "' is not a finite number"};
  }
  PoseSample p;
  p.stamp_s = v[0];
  p.frame_id = std::string(f[1]);
  p.p_frame_base = Vec3(v[2], v[3], v[4]);
  const Eigen::Quaterniond q(v[8], v[5], v[6], v[7]);
  if (std::abs(q.squaredNorm() - 1.0) > 0.01)
    return {std::nullopt, "qx qy qz qw: not a unit quaternion (|q|^2 = " + std::to_string(q.squaredNorm()) + ")"};
  p.q_frame_base = q.normalized();
  if (f.size() == 15) p.twist = BaseTwist{Vec3(v[9], v[10], v[11]), Vec3(v[12], v[13], v[14])};
  return {std::move(p), ""};
}

std::string format_pose_line(const PoseSample& p) {
  std::string out;
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, p.stamp_s).ptr);
  out += ' ' + p.frame_id;
  for (int i = 0; i < 3; ++i) append_number(out, p.p_frame_base[i]);
  append_number(out, p.q_frame_base.x());
  append_number(out, p.q_frame_base.y());
  append_number(out, p.q_frame_base.z());
  append_number(out, p.q_frame_base.w());
  if (p.twist) {
    for (int i = 0; i < 3; ++i) append_number(out, p.twist->v_base_mps[i]);
    for (int i = 0; i < 3; ++i) append_number(out, p.twist->w_base_rps[i]);
  }
  return out;
}

}  // namespace omni
