#pragma once
// One serialized ROS message of a thesis bag -> the plain record of radar_io/bag/records.hpp: the
// decoder BagReader runs on every message it delivers, public so that the fuzz harness
// (tests/fuzz/bag_message) feeds it exactly as the reader does. Plain C++ (no ROS types).

#include <cstdint>
#include <memory>

#include "radar_io/bag/records.hpp"

namespace omni {

class BagMessageDecoder {
 public:
  BagMessageDecoder();
  ~BagMessageDecoder();
  BagMessageDecoder(const BagMessageDecoder&) = delete;
  BagMessageDecoder& operator=(const BagMessageDecoder&) = delete;

  // Deserializes `size` bytes at `data` as a message of `kind` into the matching member of `out`
  // (and sets out.kind). False when the bytes do not hold a whole message of that type; never
  // throws for bad bytes.
  bool decode(BagTopicKind kind, const std::uint8_t* data, std::uint32_t size, BagMessage& out);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omni
