#pragma once
// What every program of octo_server/apps shares: its log line prefix, --version, --set, the
// exit status of a command line that does not parse (0 for --help / --version, else 2), and the
// stop flag SIGINT / SIGTERM raise.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <optional>
#include <string>
#include <vector>

namespace omni::app {

// Log lines on stderr as "NAME: level: message".
inline void start_logging(const std::string& name) {
  spdlog::set_default_logger(spdlog::stderr_color_mt(name));
  spdlog::set_pattern(name + ": %^%l%$: %v");
}

// --version prints "NAME VERSION".
inline void add_version_flag(CLI::App& app, const std::string& name) {
  app.set_version_flag("--version", name + " " + OMNI_VERSION);
}

// --set KEY=VALUE, repeatable: configuration overrides by dotted key path.
inline void add_set_option(CLI::App& app, std::vector<std::string>& overrides) {
  app.add_option("--set", overrides, "override a configuration key: --set radar.mount.yaw_deg=-90")
      ->type_name("KEY=VALUE");
}

// Parses the command line; the exit status when the program should stop now (help, version or a
// usage error, which CLI11 has printed), std::nullopt when it should run.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return std::nullopt;
}

// Set once SIGINT or SIGTERM arrived (after stop_on_signals()).
inline std::atomic<bool>& stop_flag() {
  static std::atomic<bool> stop{false};
  return stop;
}

// From now on SIGINT and SIGTERM raise stop_flag() instead of ending the program.
inline void stop_on_signals() {
  static_cast<void>(stop_flag());  // constructed before any handler can run
  const auto raise_stop = [](int) { stop_flag().store(true); };
  std::signal(SIGINT, raise_stop);
  std::signal(SIGTERM, raise_stop);
}

}  // namespace omni::app
