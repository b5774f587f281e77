#pragma once
// Where and how strongly each scene object echoes for one radar pose (docs/frames-and-signs.md#signal-model).
//
// Reflecting point: walls only at the specular point, the foot of the perpendicular from the
// radar onto the wall line when it lies within the segment; cylinders and bars at the point of
// their circle nearest the radar; points at themselves. Vertical objects reflect back only
// horizontally, so the point's height is the radar height clamped to [z_min_m, z_max_m]. This
// holds for any sensor attitude: a vertical surface's normal is horizontal, so its monostatic
// specular point does not move when the radar pitches or rolls; the attitude only changes where
// the point lies in the beam. A radar above or below the object's extent sees its end edge (the
// clamped height) along a slanted line of sight, with the side's strength.
//
// Angles are in the sensor frame of the true T_world_radar (the mount's yaw, pitch, roll and
// `inverted` included): azimuth = atan2(q_y, q_x), elevation = atan2(q_z, |q_xy|) for the line of
// sight q, so a radar pitched down by p sees a target level with it at elevation +p, and one
// flying above a point reflector sees it at negative elevation.
// Amplitude (volts, peak of the range profile):
//   wall        echo_scale_v * kWallEchoScale_m * reflectivity * gain / R          (plane: 1/R)
//   cylinder    echo_scale_v * kCylinderEchoScale * sqrt(radius_m) * reflectivity * gain / R^2
//   point       echo_scale_v * sqrt(rcs_m2) * reflectivity * gain / R^2
// times the two-way transmission of every object the line of sight crosses (sim/occlusion.hpp).
// gain is the fan beam's (beam_gain). No echo behind the sensor (|azimuth| >= 90 deg), beyond
// max_range_m, or from inside a cylinder. Not modelled: multipath, second-bounce ghosts,
// diffuse scattering off walls away from the specular point, echoes from behind a penetrated
// object's far side (e.g. the back of a bottle), the weaker diffraction off an end edge, the
// floor or ground as a reflector.

#include <optional>
#include <vector>

#include "radar_io/core/types.hpp"
#include "sim/options.hpp"
#include "sim/scene.hpp"

namespace omni {

// Tuned so that with default SimOptions a metal can (r = 0.033 m) at 1 m on boresight peaks
// about 32 dB above noise_v and a glass wall at 1.5 m about 35 dB.
inline constexpr double kCylinderEchoScale = 0.45;  // sqrt(effective RCS per metre of radius)
inline constexpr double kWallEchoScale_m = 0.3;     // plane reflector at 1 m: 0.3 x a 1 m^2 point

struct Echo {
  int object_index = -1;           // into the scene's objects
  double range_m = 0.0;            // radar origin -> reflecting point
  double amplitude_v = 0.0;        // peak magnitude in the range profile, before noise
  double azimuth_rad = 0.0;        // sensor frame, positive towards the sensor's +y
  double elevation_rad = 0.0;      // sensor frame, positive towards the sensor's +z
  double closing_speed_mps = 0.0;  // v_r: rate of range decrease, > 0 closing
  Vec2 surface_xy = Vec2::Zero();  // world xy of the reflecting point
  double surface_z_m = 0.0;        // and its world height
};

// Two-way amplitude gain of the fan beam: Gaussian in both angles, -3 dB (power) at
// beam_azimuth_3db_deg and beam_elevation_3db_deg; 1 on boresight.
double beam_gain(double azimuth_rad, double elevation_rad, const SimOptions& sim);

// Echo of one object for the true T_world_radar and the radar's world velocity, ignoring other
// objects; std::nullopt when it gives none (see the rules above).
std::optional<Echo> object_echo(const SceneObject& object, const Iso3& T_world_radar, const Vec3& v_world_radar_mps,
                                const RadarParams& params, const SimOptions& sim);

// Echoes of all objects, each attenuated by the objects its line of sight crosses. Echoes
// fully blocked (by metal) are dropped.
std::vector<Echo> scene_echoes(const std::vector<SceneObject>& objects, const Iso3& T_world_radar,
                               const Vec3& v_world_radar_mps, const RadarParams& params, const SimOptions& sim);

}  // namespace omni
