// Pose input lines (radar_io/pose/lines.hpp), split at '\n' as the pose input does; an accepted
// pose must read back from its own formatted line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "../fuzz_support.hpp"
#include "radar_io/pose/lines.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text = omni::fuzz::as_text(data, size);
  while (true) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    const omni::PoseLineResult r = omni::parse_pose_line(line);
    if (r.pose) {
      const omni::PoseLineResult again = omni::parse_pose_line(omni::format_pose_line(*r.pose));
      if (!again.pose) __builtin_trap();
    }
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return 0;
}
