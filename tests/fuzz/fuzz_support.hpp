#pragma once
// Helpers shared by the libFuzzer harnesses (tests/fuzz/*/fuzz_*.cpp).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace omni::fuzz {

// A file of this process (unique per harness and pid) holding `bytes`, for parsers the product
// calls on a path; removed at exit. Returns its path.
inline const std::filesystem::path& write_input_file(const char* harness, std::string_view bytes,
                                                     const char* suffix = "") {
  static const std::filesystem::path dir = [harness] {
    std::filesystem::path d = std::filesystem::temp_directory_path() /
                              ("omni_fuzz_" + std::string(harness) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    static const std::string keep = d.string();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return d;
  }();
  static std::filesystem::path path;
  path = dir / (std::string("input") + suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace omni::fuzz
