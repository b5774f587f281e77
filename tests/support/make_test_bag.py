#!/usr/bin/python3
"""Writes a thesis-layout ROS 1 bag with Debian's python3-rosbag: an independent writer for the
bag reader's tests (docs/data-formats.md, docs/frames-and-signs.md).

    /usr/bin/python3 tests/make_test_bag.py SPEC.json

SPEC.json (written by the C++ test) describes a small world: point targets in the map frame,
the robot driving straight at constant speed (the truth, in the map frame), a drifting map ->
odom correction published on /tf, odometry that is the truth seen through that correction
(with the Kobuki driver's repeated messages), and radar messages whose packed one-bit echoes
this script synthesises itself, per docs/data-formats.md: a second-order sigma-delta modulator per
channel (Rx1 I, Rx1 Q, Rx2 I, Rx2 Q) fed with 1.2 V plus seeded Gaussian noise plus each
target's tone, rising half at +(f_R - f_D), falling half at -(f_R + f_D), Rx2 lagging by
2 pi d sin(theta) / lambda.
Optional faults (NaN and backwards odometry, /tf without map -> odom, undecodable and short radar
messages, a radar message type of another definition and MD5) and a lidar map (/map) are added
when the spec asks. Message definitions and MD5s
come from the spec (the C++ side's, i.e. Debian's headers and the project's RadarEcho); genpy
recomputes each MD5 from its definition and the script fails if they disagree.

Prints a JSON summary of what was written (message counts per kind) on stdout.
"""

import cmath
import itertools
import json
import math
import operator
import random
import sys

import genpy
import genpy.dynamic
import rosbag
from std_msgs.msg import String

C = 299792458.0


def message_classes(types):
    """kind -> genpy class, plus every embedded type's class by its ROS name."""
    classes = {}
    for kind, t in types.items():
        generated = genpy.dynamic.generate_dynamic(t["datatype"], t["definition"])
        cls = generated[t["datatype"]]
        if cls._md5sum != t["md5sum"]:
            sys.exit("make_test_bag: %s: genpy computes MD5 %s from the definition, the spec says %s"
                     % (t["datatype"], cls._md5sum, t["md5sum"]))
        classes[kind] = cls
        classes.update(generated)
    return classes


def ros_time(t):
    return genpy.Time.from_sec(t)


def quaternion_z(yaw):
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def compose(a, b):
    """Planar poses (x, y, yaw): a * b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


class World:
    def __init__(self, spec):
        self.spec = spec
        traj = spec["trajectory"]
        self.start = (traj["x"], traj["y"], math.radians(traj["yaw_deg"]))
        self.speed = traj["speed_mps"]
        m = spec["mount"]
        self.mount = (m["x"], m["y"], math.radians(m["yaw_deg"]))
        self.mount_z = m.get("z", 0.0)
        mo = spec["map_odom"]
        self.map_odom0 = (mo["x"], mo["y"], math.radians(mo["yaw_deg"]))
        self.map_odom_rate = (mo["dx_per_s"], mo["dy_per_s"], math.radians(mo["dyaw_deg_per_s"]))

    def map_base(self, t):
        x0, y0, yaw = self.start
        d = self.speed * t
        return (x0 + d * math.cos(yaw), y0 + d * math.sin(yaw), yaw)

    def map_odom(self, t):
        return tuple(a + r * t for a, r in zip(self.map_odom0, self.map_odom_rate))

    def odom_base(self, t):
        return compose(inverse(self.map_odom(t)), self.map_base(t))

    def map_radar(self, t):
        return compose(self.map_base(t), self.mount)


def beam_gain(az, az3_deg):
    if abs(az) >= math.pi / 2:
        return 0.0
    return 2.0 ** (-0.5 * (az / math.radians(az3_deg)) ** 2)


def target_tones(world, radar, t):
    """(amplitude V, f_up Hz, f_down Hz (negative), phase Rx1, phase Rx2) per visible target."""
    lam = C / radar["carrier_hz"]
    t_d = radar["t_sweep_s"] / 2.0
    slope = radar["bandwidth_hz"] / t_d
    px, py, pyaw = world.map_radar(t)
    vx, vy = world.speed * math.cos(world.start[2]), world.speed * math.sin(world.start[2])
    tones = []
    for tg in world.spec["targets"]:
        dx, dy = tg["x"] - px, tg["y"] - py
        r = math.hypot(dx, dy)
        az = math.atan2(dy, dx) - pyaw
        az = math.atan2(math.sin(az), math.cos(az))
        amp = tg["amplitude_v"] * beam_gain(az, radar["beam_azimuth_3db_deg"]) / (r * r)
        if amp <= 0.0 or r > radar["max_range_m"]:
            continue
        v_r = (vx * dx + vy * dy) / r          # > 0 closing
        f_r = 2.0 * r / C * slope
        f_d = 2.0 * v_r / lam
        phi1 = -4.0 * math.pi * r / lam
        phi2 = phi1 - 2.0 * math.pi * radar["rx_spacing_m"] * math.sin(az) / lam
        tones.append((amp, f_r - f_d, -(f_r + f_d), phi1, phi2))
    return tones


class Noise:
    """Complex Gaussian noise, std noise_v per component, drawn once (seeded) and read in
    overlapping windows: thermal noise, and the dither that keeps the modulators' idle tones
    from forming false targets."""

    def __init__(self, noise_v, seed, n=1 << 16):
        rng = random.Random(seed)
        self.values = [complex(rng.gauss(0.0, noise_v), rng.gauss(0.0, noise_v)) for _ in range(2 * n)]
        self.n, self.offset = n, 0

    def window(self, length):
        self.offset = (self.offset + 7919) % self.n  # a prime stride: windows differ every call
        return self.values[self.offset: self.offset + length]


def phasors(tones, fs, n_r, half, rx2, noise):
    """Complex baseband of one receiver over one half sweep: noise plus the sum of the targets'
    tones, each a running product z_k = a e^(j phi) e^(j w k) (computed by itertools in C)."""
    total = noise.window(n_r)
    for amp, f_up, f_down, phi1, phi2 in tones:
        w = cmath.exp(2j * math.pi * (f_up if half == 0 else f_down) / fs)
        z0 = amp * cmath.exp(1j * (phi2 if rx2 else phi1))
        seq = itertools.accumulate(itertools.repeat(w, n_r - 1), operator.mul, initial=z0)
        total = list(map(operator.add, total, seq))
    return total


class SigmaDelta:
    """Second-order sigma-delta per channel (docs/data-formats.md#packed-echo-layout: bit 1 = 3.6 V, 0 = -1.2 V).
    Input u = (x - 1.2) / 2.4 for x = 1.2 V + I or Q; y = sign(s2), s2 += s1 - 2 y, s1 += u - y:
    quantisation noise is pushed far above the beat band."""

    def __init__(self, noise):
        self.s1 = [0.0, 0.0, 0.0, 0.0]
        self.s2 = [0.0, 0.0, 0.0, 0.0]
        self.noise = noise

    def sweep(self, tones, fs, n_r, bits):
        """Appends 2 * n_r samples of each channel to bits[c] (lists of 0/1)."""
        for half in (0, 1):
            for rx in (0, 1):
                ci, cq = 2 * rx, 2 * rx + 1
                ai, bi, aq, bq = self.s1[ci], self.s2[ci], self.s1[cq], self.s2[cq]
                out_i, out_q = bits[ci], bits[cq]
                for z in phasors(tones, fs, n_r, half, rx == 1, self.noise):
                    if bi >= 0.0:
                        out_i.append(1)
                        bi += ai - 2.0
                        ai += z.real / 2.4 - 1.0
                    else:
                        out_i.append(0)
                        bi += ai + 2.0
                        ai += z.real / 2.4 + 1.0
                    if bq >= 0.0:
                        out_q.append(1)
                        bq += aq - 2.0
                        aq += z.imag / 2.4 - 1.0
                    else:
                        out_q.append(0)
                        bq += aq + 2.0
                        aq += z.imag / 2.4 + 1.0
                self.s1[ci], self.s2[ci], self.s1[cq], self.s2[cq] = ai, bi, aq, bq


def pack(bits, pad_words):
    """Contract section 3: word i byte c = channel c, MSB = earliest sample; zero padding."""
    n = len(bits[0])
    n_words = (n + 7) // 8
    packed = []
    for c in range(4):
        b = bits[c] + [0] * (8 * n_words - n)
        packed.append([(b[8 * i] << 7) | (b[8 * i + 1] << 6) | (b[8 * i + 2] << 5) | (b[8 * i + 3] << 4)
                       | (b[8 * i + 4] << 3) | (b[8 * i + 5] << 2) | (b[8 * i + 6] << 1) | b[8 * i + 7]
                       for i in range(n_words)])
    words = [packed[0][i] | (packed[1][i] << 8) | (packed[2][i] << 16) | (packed[3][i] << 24)
             for i in range(n_words)]
    return words + [0] * pad_words


class Recording:
    """The messages of one bag, collected as (record time, topic, message), with counts."""

    def __init__(self, spec):
        self.spec, self.world = spec, World(spec)
        self.cls = message_classes(spec["types"])
        variant = spec.get("radar_variant")  # another RadarEcho definition: its own MD5, unchecked
        if variant:
            generated = genpy.dynamic.generate_dynamic(variant["datatype"], variant["definition"])
            self.cls["radar"] = generated[variant["datatype"]]
        self.topics, self.frames = spec["topics"], spec["frames"]
        self.t0, self.duration = spec["start_time_s"], spec["duration_s"]
        self.latency = spec.get("latency_s", 0.001)
        self.faults = spec.get("faults", {})
        self.out = []
        self.counts = dict.fromkeys(["radar", "odometry", "odometry_repeats", "tf", "map", "short_echo",
                                     "undecodable", "odometry_nan", "odometry_backwards",
                                     "tf_without_map_odom"], 0)

    def add(self, t, topic, message, count):
        self.out.append((t + self.latency, topic, message))
        self.counts[count] += 1

    def odometry_message(self, t, pose, seq):
        m = self.cls["odometry"]()
        m.header.seq, m.header.stamp, m.header.frame_id = seq, ros_time(self.t0 + t), self.frames["odom"]
        m.child_frame_id = self.frames["base"]
        m.pose.pose.position.x, m.pose.pose.position.y = pose[0], pose[1]
        o = m.pose.pose.orientation
        o.x, o.y, o.z, o.w = quaternion_z(pose[2])
        return m

    def odometry(self):
        od, topic = self.spec["odometry"], self.topics["odom"]
        for i in range(int(round(self.duration / od["period_s"])) + 1):
            t = i * od["period_s"]
            self.add(t, topic, self.odometry_message(t, self.world.odom_base(t), i), "odometry")
            if od.get("repeat_every") and i % od["repeat_every"] == 1:  # same values, stamp nudged
                dt = od["repeat_dt_s"]
                self.add(t + dt, topic, self.odometry_message(t + dt, self.world.odom_base(t), i), "odometry_repeats")
        for t in self.faults.get("odometry_nan_at_s", []):
            self.add(t, topic, self.odometry_message(t, (float("nan"), 0.0, 0.0), 0), "odometry_nan")
        for t in self.faults.get("odometry_backwards_at_s", []):  # stamped 0.3 s in the past
            self.add(t, topic, self.odometry_message(t - 0.3, self.world.odom_base(t - 0.31), 0), "odometry_backwards")

    def transform(self, t, parent, child, pose):
        s = self.cls["geometry_msgs/TransformStamped"]()
        s.header.stamp, s.header.frame_id, s.child_frame_id = ros_time(self.t0 + t), parent, child
        s.transform.translation.x, s.transform.translation.y = pose[0], pose[1]
        r = s.transform.rotation
        r.x, r.y, r.z, r.w = quaternion_z(pose[2])
        return s

    def tf(self):
        mo, tf_cls, topic = self.spec["map_odom"], self.cls["tf"], self.topics["tf"]
        parent = ("/" if mo.get("leading_slash") else "") + self.frames["map"]
        if mo.get("period_s", 0) > 0:
            for i in range(int(round(self.duration / mo["period_s"])) + 1):
                t = i * mo["period_s"]
                pose = self.world.map_odom(t)
                self.add(t, topic, tf_cls(transforms=[self.transform(t, parent, self.frames["odom"], pose)]), "tf")
        for t in self.faults.get("tf_without_map_odom_at_s", []):
            only_base = self.transform(t, self.frames["odom"], self.frames["base"], self.world.odom_base(t))
            self.add(t, topic, tf_cls(transforms=[only_base]), "tf_without_map_odom")

    def radar(self):
        radar, topic = self.spec["radar"], self.topics["radar"]
        fs = radar["sample_rate_hz"]
        n_s = int(round(fs * radar["t_sweep_s"]))
        n_r = n_s // 2
        sd = SigmaDelta(Noise(radar.get("noise_v", 0.1), radar.get("seed", 1)))
        short_at = set(self.faults.get("short_echo_index", []))
        for i in range(int(self.duration / radar["period_s"])):
            t = i * radar["period_s"] + radar.get("offset_s", 0.0)
            bits = [[], [], [], []]
            for j in range(radar["n_sweeps"]):
                sd.sweep(target_tones(self.world, radar, t + j * radar["t_sweep_s"]), fs, n_r, bits)
                if n_s > 2 * n_r:  # odd N_s: one sample after the falling half, ignored by decoders
                    for c in range(4):
                        bits[c].append(0)
            m = self.cls["radar"]()
            m.header.seq, m.header.stamp, m.header.frame_id = i, ros_time(self.t0 + t), "radar"
            if hasattr(m, "ric_config"):
                m.ric_config = radar["ric_config"]
            m.n_sweeps, m.t_sweep = radar["n_sweeps"], radar["t_sweep_s"]
            m.packed_echo = pack(bits, radar.get("pad_words", 0))
            if i in short_at:
                m.packed_echo = m.packed_echo[: len(m.packed_echo) // 2]
                self.counts["short_echo"] += 1
            self.add(t, topic, m, "radar")
        for t in self.faults.get("undecodable_radar_at_s", []):
            # python3-rosbag keeps one connection per topic: these bytes land under the RadarEcho
            # connection (so t must follow the first radar message) and do not deserialize as one.
            self.add(t, topic, String(data="not a RadarEcho"), "undecodable")

    def lidar_map(self):
        """Occupied discs at the targets, free within a band of y, unknown elsewhere."""
        lm = self.spec.get("lidar_map")
        if not lm:
            return
        g = self.cls["map"]()
        g.header.stamp, g.header.frame_id = ros_time(self.t0 + self.duration), self.frames["map"]
        g.info.resolution, g.info.width, g.info.height = lm["resolution_m"], lm["width"], lm["height"]
        g.info.origin.position.x, g.info.origin.position.y = lm["origin_x_m"], lm["origin_y_m"]
        g.info.origin.orientation.w = 1.0
        cells = []
        for iy in range(lm["height"]):
            for ix in range(lm["width"]):
                x = lm["origin_x_m"] + (ix + 0.5) * lm["resolution_m"]
                y = lm["origin_y_m"] + (iy + 0.5) * lm["resolution_m"]
                occupied = any(math.hypot(x - tg["x"], y - tg["y"]) <= lm["target_radius_m"]
                               for tg in self.spec["targets"])
                known = lm["known_y_min_m"] <= y <= lm["known_y_max_m"]
                cells.append(100 if occupied else (0 if known else -1))
        g.data = cells
        self.add(self.duration, self.topics["map"], g, "map")

    def write(self, path):
        self.out.sort(key=lambda m: m[0])  # stable: equal times keep their order of creation
        bag = rosbag.Bag(path, "w", compression=self.spec.get("compression", "none"),
                         chunk_threshold=self.spec.get("chunk_threshold", 768 * 1024))
        try:
            for t, topic, m in self.out:
                bag.write(topic, m, ros_time(self.t0 + t))
        finally:
            bag.close()


def main():
    spec = json.load(open(sys.argv[1]))
    recording = Recording(spec)
    recording.odometry()
    recording.tf()
    recording.radar()
    recording.lidar_map()
    recording.write(spec["out"])
    json.dump(recording.counts, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
