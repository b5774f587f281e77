#pragma once
// Options of the offline run (configuration section `offline`). Plain C++: octo_config composes
// its keys (offline_option_keys.hpp).

namespace omni {

struct OfflineOptions {
  // 2: the source (bag reading, decoding, the range transform) runs on a second thread ahead of
  // the mapping (Doppler, projection, the OcTree), a bounded queue between; the map is the same
  // as with 1 (frames keep their order). Live sources (tcp:, usb) always read on one thread.
  int threads = 2;
  // Frames the reading thread may hold ahead of the mapping (threads = 2).
  int queue_frames = 256;
};

}  // namespace omni
