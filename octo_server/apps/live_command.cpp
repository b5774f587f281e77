// The live command: map while serving the map over HTTP, until SIGINT / SIGTERM; then save.
// A failure at run time exits 1 (as offline), after the server saved what was mapped.

#include <spdlog/spdlog.h>
#include <csignal>
#include <cstdio>

#include "command.hpp"
#include "octo_server/live/run.hpp"
#include "radar_io/link/socket.hpp"

namespace omni::app {

int run_live_command(Invocation& run) {
  LiveRunOptions live;
  try {
    const net::Endpoint at = net::parse_endpoint(run.http);
    live.http_host = at.host;
    live.http_port = at.port;
  } catch (const std::invalid_argument& e) {
    spdlog::error("--http {}", e.what());
    return 2;
  }
  live.realtime = run.realtime;
  live.stop = run.stop;
  live.config_file = run.config_file;
  live.progress = run.progress;
  live.info = [](const std::string& line) { spdlog::info("{}", line); };
  live.warn = [](const std::string& line) { spdlog::warn("{}", line); };
  // Straight to stderr, once: not through the logger, whose sinks may be files.
  live.announce_token = [](const std::string& token) {
    std::fprintf(stderr,
                 "octo_server: --http listens beyond loopback: POST /save, /reset, /clear_bbox need this token "
                 "(Authorization: Bearer TOKEN, or ?token=): %s\n",
                 token.c_str());
    std::fflush(stderr);
  };
  std::signal(SIGPIPE, SIG_IGN);
  int status = 0;
  try {
    status = run_live(run.config, *run.source, std::move(run.map), live);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}: {}", run.config_file, e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    status = 1;
  }
  for (const std::string& warning : run.source->warnings()) spdlog::warn("{}", warning);
  if (!close_recording(run)) status = 1;  // the source thread, which fed it, has ended
  return status;
}

}  // namespace omni::app
