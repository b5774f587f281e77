// radar_emulator: streams any source (a simulated scene, a bag) as a radar link, in the wire
// format of README.md "Wire format", for `octo_server --source tcp:HOST:PORT`.
//   radar_emulator --config FILE [--source URI] --listen HOST:PORT [--speed X] [--set KEY=VALUE ...]
// Exit status: 0 streamed to the end (or stopped by SIGINT / SIGTERM), 2 bad usage or
// configuration, 1 failure at run time.

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "octo_server/config_loader.hpp"
#include "octo_server/source_factory.hpp"
#include "radar_io/tcp_streamer.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("radar_emulator"));
  spdlog::set_pattern("radar_emulator: %^%l%$: %v");

  CLI::App app{"radar_emulator: streams a source as a radar link (sweep + odometry packets over TCP)"};
  std::string config_file, source_uri, listen = "127.0.0.1:7000";
  std::vector<std::string> overrides;
  double speed = 1.0;
  app.add_option("--config", config_file, "YAML configuration (radar constants, the simulator, source.uri)")->required();
  app.add_option("--source", source_uri, "sim:SCENE.yaml | bag:FILE.bag (overrides source.uri)");
  app.add_option("--listen", listen, "HOST:PORT to serve on (port 0: any free port, printed)")->capture_default_str();
  app.add_option("--speed", speed, "pace: 1 real time, 4 four times faster, 0 as fast as the client reads")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--set", overrides, "override a configuration key")->type_name("KEY=VALUE");
  app.set_version_flag("--version", std::string("radar_emulator ") + OMNI_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (!source_uri.empty()) overrides.push_back("source.uri=" + source_uri);
  omni::AppConfig config;
  std::unique_ptr<omni::Source> source;
  omni::net::Socket listener;
  omni::net::Endpoint endpoint;
  try {
    config = omni::load_config(config_file, overrides);
    if (config.source_uri.empty()) throw std::invalid_argument("no source: give --source URI or source.uri in " + config_file);
    if (config.source_uri.starts_with("tcp:")) throw std::invalid_argument("--source tcp: would stream a link into itself");
    endpoint = omni::net::parse_endpoint(listen);
    source = omni::open_source(config.source_uri, config);
    listener = omni::net::listen_tcp(endpoint);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  endpoint.port = omni::net::local_port(listener);
  spdlog::info("listening on {} ({} at {}x)", endpoint.str(), source->describe(), speed);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  omni::StreamerOptions options;
  options.speed = speed;
  omni::TcpStreamer streamer(std::move(listener), *source, options);
  try {
    streamer.run(&g_stop, [](const std::string& line) { spdlog::info("{}", line); });
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", source->describe(), e.what());
    return 1;
  }
  const omni::StreamerStats& s = streamer.stats();
  spdlog::info("{}: {} frames in {} packets to {} client(s){}", g_stop ? "stopped" : "stream ended", s.frames, s.packets,
               s.clients, s.lost_clients ? " (" + std::to_string(s.lost_clients) + " lost)" : "");
  return 0;
}
