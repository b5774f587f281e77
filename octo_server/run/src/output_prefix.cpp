#include "octo_server/run/output_prefix.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace omni {

std::string check_output_prefix(const std::string& prefix) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(prefix).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "output folder '" + dir.string() + "' cannot be created: " + ec.message();
  if (access(dir.c_str(), W_OK) != 0) return "output folder '" + dir.string() + "' is not writable";
  return "";
}

}  // namespace omni
