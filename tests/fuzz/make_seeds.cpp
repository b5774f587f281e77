// Writes the seed corpora of the fuzz harnesses (tests/fuzz/<name>/corpus/) with the project's own
// writers: wire streams, echo payloads, a small bag (whole and cut short), pose lines, a views file,
// a .ot map, VCO tables and a USB kit stream. Run by `scripts/fuzz --seeds`; the output is committed.
// Usage: fuzz_make_seeds TESTS_FUZZ_DIR
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "octo_server/export/exports.hpp"
#include "octo_server/export/hit_views_file.hpp"
#include "octo_server/map/radar_map.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/link/wire.hpp"
#include "radar_io/pose/lines.hpp"
#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/vco.hpp"

namespace fs = std::filesystem;
using namespace omni;

namespace {

fs::path g_root;

void put(const std::string& harness, const std::string& name, const std::string& bytes) {
  const fs::path dir = g_root / harness / "corpus";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string str(const std::vector<std::uint8_t>& v) {
  return {v.begin(), v.end()};
}

RadarEcho small_echo(double stamp_s, int n_sweeps) {
  RadarEcho e;
  e.stamp_s = stamp_s;
  e.ric_config = "06-FE-00-69-00-00-00-00-00-00-00-00-00-00-00-00-00-00-00";
  e.n_sweeps = static_cast<std::uint8_t>(n_sweeps);
  e.t_sweep_s = 0.5e-3;  // 32 samples per sweep at 64 kHz (the harnesses' slow rate)
  e.packed_echo.resize(static_cast<std::size_t>(4 * n_sweeps));
  for (std::size_t i = 0; i < e.packed_echo.size(); ++i)
    e.packed_echo[i] = 0x9E3779B9u * static_cast<std::uint32_t>(i + 1);
  return e;
}

PoseSample pose_at(double t, bool twist) {
  PoseSample p;
  p.stamp_s = 1700000000.0 + t;
  p.p_frame_base = Vec3(0.5 * t, 0.1 * t, 0.0);
  p.q_frame_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d::UnitZ()));
  if (twist) p.twist = BaseTwist{Vec3(0.5, 0.0, 0.0), Vec3(0.0, 0.0, 0.2)};
  return p;
}

wire::SweepPacket small_sweep(double stamp_s, int channels) {
  wire::SweepPacket s;
  s.stamp_s = stamp_s;
  s.sensor_index = 0;
  s.profile.bin_m = 0.05;
  const std::vector<cfloat> bins(16, cfloat(0.25f, -0.5f));
  s.profile.rx1_up = s.profile.rx2_up = s.profile.rx1_down = s.profile.rx2_down = bins;
  if (channels == 6) s.profile.rx3_up = s.profile.rx3_down = bins;
  return s;
}

void wire_seeds() {
  std::string stream;
  std::uint32_t seq = 0;
  for (const wire::Packet& p : std::vector<wire::Packet>{small_sweep(1.0, 4), small_echo(1.01, 2), pose_at(0.0, true),
                                                         small_sweep(1.02, 6), wire::EndOfStream{}})
    stream += str(wire::encode(p, seq++));
  put("wire", "stream_all_at_once", std::string(1, '\0') + stream);
  put("wire", "stream_7_byte_reads", std::string(1, '\7') + stream);
  put("wire", "sweep_only", std::string(1, '\0') + str(wire::encode(small_sweep(2.0, 4), 0)));
  // A stream with a corrupt byte in the middle: the decoder resynchronises.
  std::string bad = stream;
  bad[bad.size() / 2] ^= 0x5A;
  put("wire", "stream_corrupt", std::string(1, '\0') + bad);

  // Payloads alone (byte 0 = 0x80 | type - 1), for parse_payload.
  const std::pair<int, wire::Packet> singles[] = {{0, small_sweep(3.0, 4)},
                                                  {0, small_sweep(3.1, 6)},
                                                  {1, small_echo(3.2, 2)},
                                                  {2, pose_at(2.0, true)},
                                                  {2, pose_at(2.5, false)}};
  int k = 0;
  for (const auto& [type, p] : singles)
    put("wire", "payload_" + std::to_string(k++),
        std::string(1, static_cast<char>(0x80 | type)) + str(wire::encode(p, 0)).substr(wire::kHeaderBytes));

  for (int n : {1, 3}) {
    const std::string packet = str(wire::encode(small_echo(5.0, n), 0));
    put("echo", "echo_" + std::to_string(n) + "_sweeps", std::string(1, '\2') + packet.substr(wire::kHeaderBytes));
  }
}

void bag_seeds() {
  const fs::path tmp = fs::temp_directory_path() / ("omni_fuzz_seed_" + std::to_string(::getpid()) + ".bag");
  {
    BagOptions options;
    BagWriter w(tmp.string(), options);
    for (int i = 0; i < 3; ++i) {
      const double t = 100.0 + 0.1 * i;
      w.on_odometry(t, pose_at(0.1 * i, false).T_frame_base());
      w.on_map_odom(t, Iso3::Identity());
      w.on_echo(small_echo(t + 0.01, 1));
    }
    OccupancyGrid grid;
    grid.stamp_s = 100.5;
    grid.frame_id = "map";
    grid.resolution_m = 0.5;
    grid.width = 4;
    grid.height = 3;
    grid.cells = {-1, 0, 100, 0, 0, 0, 50, -1, 100, 100, 0, 0};
    w.on_map(grid);
    w.close();
  }
  std::ifstream in(tmp, std::ios::binary);
  const std::string bag((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(tmp);
  put("bag", "small_indexed.bag", bag);
  // Cut short (the index lies beyond the end): read record by record.
  put("bag", "cut_at_90_percent.bag", bag.substr(0, bag.size() * 9 / 10));
  put("bag", "cut_at_60_percent.bag", bag.substr(0, bag.size() * 6 / 10));
}

void pose_seeds() {
  put("pose", "lines",
      format_pose_line(pose_at(0.0, false)) + "\n" + format_pose_line(pose_at(1.5, true)) + "\r\n" +
          "# a comment\n\n1700000002.0\tmap\t1 2 0 0 0 0.7071067811865476 0.7071067811865476\n");
  put("pose", "bad_quaternion", "1700000000.0 odom 0 0 0 0 0 0 2\n");
}

void map_seeds() {
  MapOptions options;  // the views harness's map (default resolution)
  RadarMap map(options);
  for (int i = 0; i < 4; ++i)
    map.add_evidence(Vec3(0.3 * i, 0.1, 0.05), 1.0, 2.0f, Vec3(1.0, 0.1 * i, 0.0).normalized());
  map.add_evidence(Vec3(0.3, 0.1, 0.05), 1.0, 2.0f, Vec3(0.0, 1.0, 0.0));
  put("views", "four_voxels_views.bin", hit_views_bytes(map));

  MapOptions coarse;
  coarse.resolution_m = 0.1;  // the ot harness's resolution
  RadarMap ot_map(coarse);
  for (int i = 0; i < 6; ++i) ot_map.add_evidence(Vec3(0.2 * i, -0.3, 0.1 * i), 1.0, 1.0f);
  ot_map.add_miss(Vec3(0.5, 0.5, 0.0), 1.0);
  put("ot", "small.ot", ot_bytes(ot_map.tree()));
}

void vco_seeds() {
  std::ostringstream tri;
  for (double v : usb::default_vco_triangle_v()) tri << v << "\n";
  put("vco", "default_triangle.txt", tri.str());
  put("vco", "short_mixed_separators.txt", "# measured curve\n0.0, 0.5; 1.0\n1.5\t2.0 # rising\n3.0,2.5;2.0\n");
}

// A kit acquisition as the FTDI chip delivers it (docs/usb-protocol.md): per sweep the header
// 80 00 00 00 | L | 4 L bytes (B data), the FIFO cut into packets that start with 2 status bytes.
// The harness reads bytes 0..3 as: B = 8 (1 + b0 % 32), sweeps 1 + b1 % 8, transfer packets, 64/512.
void usb_seeds() {
  const std::size_t sweep_bytes = 16;  // b0 = 1
  const int n_sweeps = 3;              // b1 = 2
  std::vector<std::uint8_t> fifo;
  for (int j = 0; j < n_sweeps; ++j) {
    std::uint8_t word[4];
    usb::store_le32(usb::kSweepToken, word);
    fifo.insert(fifo.end(), word, word + 4);
    usb::store_le32(static_cast<std::uint32_t>(sweep_bytes / 4), word);
    fifo.insert(fifo.end(), word, word + 4);
    for (std::size_t b = 0; b < sweep_bytes; ++b) fifo.push_back(static_cast<std::uint8_t>(0x11 * j + b));
  }
  const std::size_t packet = 64;  // b3 even
  std::string stream = {'\1', '\2', '\1', '\0'};
  for (std::size_t i = 0; i < fifo.size(); i += packet - 2) {
    stream += "\x31\x60";  // modem status bytes
    const std::size_t n = std::min(packet - 2, fifo.size() - i);
    stream.append(reinterpret_cast<const char*>(fifo.data() + i), n);
  }
  put("usb", "three_sweeps", stream);
  put("usb", "register_reply_and_ric",
      std::string("\0\0\0\xFF\x04\x03\x02\x01", 8) + "06-FE-00-69-00-00-00-00-00-00-00-00-00-00-00-00-00-00-00");
}

void http_seeds() {
  put("http", "occupancy", "x=1.0&y=-2.5&z=0.1\n");
  put("http", "save_prefix", "\n{\"prefix\": \"snapshot_1\"}");
  put("http", "clear_bbox", "x=1e3\n{\"min\": [-1, -1, 0], \"max\": [1.5, 2, 0.5]}");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds TESTS_FUZZ_DIR\n";
    return 2;
  }
  g_root = argv[1];
  wire_seeds();
  bag_seeds();
  pose_seeds();
  map_seeds();
  vco_seeds();
  usb_seeds();
  http_seeds();
  return 0;
}
