#pragma once
// Test bags written by an independent writer: tests/support/make_test_bag.py on Debian's python3-rosbag.

#include <nlohmann/json.hpp>
#include <string>

namespace omni::test {

// A small world for make_test_bag.py (its docstring describes the keys): two point targets left
// of a robot driving 2 m along +x at 0.25 m/s in the map frame, the RIC60A mount of
// config/ric60a_kobuki.yaml (y 0.15 m, looking left), 0.5 ms sweeps in pairs every 2 cm, a
// map -> odom correction of (0.4 m, -0.3 m, 8 deg) drifting slowly, odometry at 50 Hz with a
// repeat after every fifth message, padded echoes. No faults, no lidar map.
nlohmann::json default_bag_spec();

struct PythonBag {
  std::string path;        // read-only: shared by every test that asks for the same spec
  nlohmann::json summary;  // the script's message counts; null when it failed (test failed too)
};

// The bag make_test_bag.py writes for `spec` (the message types, datatype, MD5 and definition from
// the C++ side, are added), run with /usr/bin/python3 once and cached under the build tree by the
// spec's and the script's text, so that test processes running in parallel share it.
PythonBag python_bag(nlohmann::json spec);

// A fresh, empty folder for the running test's own files (named after the test).
std::string test_folder();

}  // namespace omni::test
