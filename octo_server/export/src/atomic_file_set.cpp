#include "octo_server/export/atomic_file_set.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#include "octo_server/export/atomic_file.hpp"

namespace omni {
namespace fs = std::filesystem;
namespace {

constexpr const char* kNothingReplaced = "; no file of the set was replaced";

std::string quoted(const fs::path& p) {
  std::string q(1, '\'');  // built up in steps: GCC 12 warns (-Wrestrict) about "'" + string
  q += p.string();
  q += '\'';
  return q;
}

// The name the file replaced at path is kept under until the whole set is in place.
fs::path backup_path_for(const fs::path& path) {
  fs::path b = temp_path_for(path);
  b += ".old";
  return b;
}

// A second name for the file at path (a hard link, else a copy), or nullopt when there is none.
// Throws std::runtime_error when path is a directory or no second name can be made.
std::optional<fs::path> keep_old(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st)) return std::nullopt;
  if (fs::is_directory(st)) throw std::runtime_error("it is a directory");
  const fs::path backup = backup_path_for(path);
  fs::remove(backup, ec);
  if (::link(path.c_str(), backup.c_str()) == 0) return backup;
  const int link_errno = errno;
  fs::copy_file(path, backup, ec);
  if (ec)
    throw std::runtime_error("cannot keep the old file (link: " + std::string(std::strerror(link_errno)) +
                             ", copy: " + ec.message() + ")");
  return backup;
}

}  // namespace

AtomicFileSet::~AtomicFileSet() {
  discard();
}

void AtomicFileSet::discard() noexcept {
  for (const Staged& s : staged_) {
    std::error_code ignored;
    fs::remove(s.tmp, ignored);
  }
  staged_.clear();
}

std::uintmax_t AtomicFileSet::write(const fs::path& path, const Writer& writer) {
  try {
    require_writable_directory(path.parent_path());
    std::error_code ec;
    if (fs::is_directory(fs::symlink_status(path, ec))) throw ExportError("it is a directory");
    for (const Staged& s : staged_)
      if (s.path == path) throw ExportError("it is already in this set of files");
  } catch (const ExportError& e) {
    discard();
    throw ExportError("cannot write " + quoted(path) + ": " + e.what() + kNothingReplaced);
  }
  try {
    staged_.push_back({path, write_temp_file(path, writer)});
    return fs::file_size(staged_.back().tmp);
  } catch (const ExportError& e) {
    discard();
    throw ExportError(e.what() + std::string(kNothingReplaced));
  } catch (const std::exception& e) {
    discard();
    throw ExportError("cannot write " + quoted(path) + ": " + e.what() + kNothingReplaced);
  }
}

std::uintmax_t AtomicFileSet::write(const fs::path& path, const std::string& content) {
  return write(path, [&content](const fs::path& tmp) { write_bytes(tmp, content); });
}

void AtomicFileSet::commit() {
  std::vector<std::optional<fs::path>> backups;  // of staged_[0 .. backups.size()), all renamed
  std::set<fs::path> folders;
  for (const Staged& s : staged_) {
    folders.insert(s.path.parent_path().empty() ? fs::path(".") : s.path.parent_path());
    std::optional<fs::path> backup;
    std::error_code ec;
    std::string why;
    try {
      backup = keep_old(s.path);
      fs::rename(s.tmp, s.path, ec);
      if (ec) why = ec.message();
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty()) {
      backups.push_back(std::move(backup));
      continue;
    }
    if (backup) fs::remove(*backup, ec);  // the old file is still in place
    // Undo the renames before this one: each target gets its old file back (or none).
    std::string undo;
    for (std::size_t i = backups.size(); i-- > 0;) {
      const fs::path& target = staged_[i].path;
      std::error_code uec;
      if (backups[i])
        fs::rename(*backups[i], target, uec);
      else
        fs::remove(target, uec);
      if (uec) undo += "; could not restore " + quoted(target) + ": " + uec.message();
    }
    const fs::path failed = s.path;  // s goes with the set
    discard();                       // the temporaries not renamed yet
    for (const fs::path& f : folders) sync_directory(f);
    throw ExportError("cannot write " + quoted(failed) + ": " + why + (undo.empty() ? kNothingReplaced : undo));
  }
  for (const std::optional<fs::path>& b : backups) {
    std::error_code ignored;
    if (b) fs::remove(*b, ignored);
  }
  staged_.clear();
  for (const fs::path& f : folders) sync_directory(f);
}

}  // namespace omni
