#include "radar_io/bag/message_decoder.hpp"

#include "codec.hpp"

namespace omni {

class BagMessageDecoder::Impl {
 public:
  rosbag_codec::Decoder decoder;
};

BagMessageDecoder::BagMessageDecoder() : impl_(std::make_unique<Impl>()) {}
BagMessageDecoder::~BagMessageDecoder() = default;

bool BagMessageDecoder::decode(BagTopicKind kind, const std::uint8_t* data, std::uint32_t size, BagMessage& out) {
  return impl_->decoder.decode(kind, data, size, out);
}

}  // namespace omni
