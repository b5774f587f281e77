#include "octo_server/export/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace omni {
namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Flushes file (or directory) contents to disk. Filesystems without fsync support are accepted.
void sync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    if (directory) return;  // best effort for the directory entry
    throw std::runtime_error("cannot reopen temporary file " + quoted(p) + ": " + std::strerror(errno));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && !directory && err != EINVAL && err != EROFS) {
    throw std::runtime_error("fsync of " + quoted(p) + " failed: " + std::strerror(err));
  }
}

}  // namespace

void require_writable_directory(const fs::path& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  std::error_code ec;
  if (!fs::exists(d, ec)) {
    throw ExportError("output directory " + quoted(d) + " does not exist");
  }
  if (!fs::is_directory(d, ec)) {
    throw ExportError("output directory " + quoted(d) + " is not a directory");
  }
  if (::access(d.c_str(), W_OK | X_OK) != 0) {
    throw ExportError("output directory " + quoted(d) + " is not writable: " + std::strerror(errno));
  }
}

fs::path temp_path_for(const fs::path& path) {
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  return tmp;
}

fs::path write_temp_file(const fs::path& path, const std::function<void(const fs::path& tmp)>& writer) {
  const fs::path tmp = temp_path_for(path);
  try {
    writer(tmp);
    if (!fs::is_regular_file(tmp)) throw std::runtime_error("the writer produced no file");
    sync_path(tmp, false);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ExportError("cannot write " + quoted(path) + ": " + e.what());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ExportError("cannot write " + quoted(path) + ": unknown error");
  }
  return tmp;
}

void sync_directory(const fs::path& dir) {
  sync_path(dir.empty() ? fs::path(".") : dir, true);
}

void write_file_atomically(const fs::path& path, const std::function<void(const fs::path& tmp)>& writer) {
  try {
    require_writable_directory(path.parent_path());
  } catch (const ExportError& e) {
    throw ExportError("cannot write " + quoted(path) + ": " + e.what());
  }
  const fs::path tmp = write_temp_file(path, writer);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ExportError("cannot write " + quoted(path) + ": " + ec.message());
  }
  sync_directory(path.parent_path());
}

void write_bytes(const fs::path& file, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot open " + quoted(file) + ": " + std::strerror(errno));
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (out.fail()) throw std::runtime_error("write to " + quoted(file) + " failed");
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  write_file_atomically(path, [&content](const fs::path& tmp) { write_bytes(tmp, content); });
}

}  // namespace omni
