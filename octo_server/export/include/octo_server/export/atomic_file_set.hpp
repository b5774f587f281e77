#pragma once
// A set of output files replaced together, all or nothing as far as POSIX allows: every file is
// first written to its temporary sibling and fsynced; only then are they renamed into place, in
// the order they were written (so the last one, e.g. a report listing the others, appears last).
// A failure while writing or renaming leaves every target as it was before (an old file keeps
// its bytes, a missing one stays missing) and no temporary or backup file behind.
//
// A reader can still see the set half-way through the renames (microseconds); the last file of
// the set is the one to check the others against.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace omni {

class AtomicFileSet {
 public:
  using Writer = std::function<void(const std::filesystem::path& tmp)>;

  AtomicFileSet() = default;
  // Removes the temporary files of a set that was not committed.
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  // Writes path's temporary sibling (temp_path_for) now: writer(tmp) creates it, then it is
  // fsynced; path itself is not touched. Returns the file's size in bytes. Throws ExportError
  // naming path (its folder missing or not writable, path an existing directory or already in
  // the set, the writer failing); every temporary file of the set is removed first.
  std::uintmax_t write(const std::filesystem::path& path, const Writer& writer);
  // Same, with the whole content given as bytes.
  std::uintmax_t write(const std::filesystem::path& path, const std::string& content);

  // Renames every written file onto its path, in order, keeping a hard link (or, where the
  // filesystem has none, a copy) of each file it replaces until all are in place. When a rename
  // fails, the ones before it are undone and an ExportError naming the file that failed is
  // thrown. Then fsyncs the folders. The set is empty afterwards, committed or not.
  void commit();

 private:
  struct Staged {
    std::filesystem::path path, tmp;
  };
  // Removes every temporary file and forgets the set.
  void discard() noexcept;

  std::vector<Staged> staged_;
};

}  // namespace omni
