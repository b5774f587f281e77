#pragma once
// Crash-safe output files: every export is written to a temporary sibling and renamed onto its
// final name, so a reader never sees a half-written map.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace omni {

// An output file could not be written; what() names the final path and the reason.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ExportError unless dir (empty = current directory) is an existing, writable directory.
void require_writable_directory(const std::filesystem::path& dir);

// The temporary sibling used for path: "<path>.tmp.<pid>" in the same directory.
std::filesystem::path temp_path_for(const std::filesystem::path& path);

// Calls writer(tmp) to create tmp = temp_path_for(path) and fsyncs it; returns tmp (path itself
// is not touched). On any failure tmp is removed and an ExportError naming path is thrown.
std::filesystem::path write_temp_file(const std::filesystem::path& path,
                                      const std::function<void(const std::filesystem::path& tmp)>& writer);

// Flushes a directory's entries (renames into it) to disk; best effort, never throws.
void sync_directory(const std::filesystem::path& dir);

// Checks path's directory, calls writer(tmp) to create tmp = temp_path_for(path), fsyncs it and
// renames it onto path. On any failure (including an exception from writer) tmp is removed and an
// ExportError naming path and the reason is thrown; an existing file at path is left untouched.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& tmp)>& writer);

// Same, with the whole file content given as bytes.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Writes content to file as it is (not atomically: a helper for writers). Throws
// std::runtime_error naming file.
void write_bytes(const std::filesystem::path& file, const std::string& content);

}  // namespace omni
