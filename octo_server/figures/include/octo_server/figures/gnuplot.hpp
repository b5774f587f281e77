#pragma once
// Drives gnuplot (Debian gnuplot-nox, pngcairo terminal) from C++: data and script files in a
// private temporary folder, one gnuplot process per figure.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace omni {

// gnuplot is missing, lacks pngcairo, or failed on a script; what() says which (with
// gnuplot's own message).
class GnuplotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Absolute path of the first executable "gnuplot" in the ':'-separated `search_path` (normally
// $PATH) that has the pngcairo terminal. Throws GnuplotError with an install hint otherwise.
std::filesystem::path find_gnuplot(const std::string& search_path);

// Same, searching the process's PATH.
std::filesystem::path find_gnuplot();

// A fresh folder under the system temporary directory, removed with its content on destruction.
class PlotWorkspace {
 public:
  PlotWorkspace();  // throws GnuplotError when no folder can be created
  ~PlotWorkspace();
  PlotWorkspace(const PlotWorkspace&) = delete;
  PlotWorkspace& operator=(const PlotWorkspace&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Writes raw bytes to dir()/name and returns the path. Throws GnuplotError on I/O failure.
  std::filesystem::path write(const std::string& name, const void* bytes, std::size_t size) const;
  // Native-endian float32 array, as gnuplot's `binary format='%float32'` reads it.
  std::filesystem::path write_floats(const std::string& name, const std::vector<float>& values) const;

 private:
  std::filesystem::path dir_;
};

// Runs `gnuplot script` (script written to the workspace), gnuplot's stdout and stderr going to a
// log there. Throws GnuplotError with the log's text if gnuplot cannot start or exits non-zero
// (it does on any script error).
void run_gnuplot(const std::filesystem::path& gnuplot, const PlotWorkspace& workspace, const std::string& script);

// A gnuplot single-quoted string literal of `text` (quotes doubled; no other escapes exist).
std::string gnuplot_quote(const std::string& text);

}  // namespace omni
