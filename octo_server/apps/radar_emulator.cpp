// radar_emulator: streams any source (a simulated scene, a bag) as a radar link, in the wire
// format of README.md "Wire format", for `octo_server --source tcp:HOST:PORT`.
//   radar_emulator [--config FILE] [--source URI] --listen HOST:PORT [--speed X] [--set KEY=VALUE ...]
// Without --config it runs on octo_server's built-in defaults (the same keys and values).
// Exit status: 0 streamed to the end (or stopped by SIGINT / SIGTERM), 2 bad usage or
// configuration, 1 failure at run time.

#include <csignal>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/source_factory.hpp"
#include "program.hpp"
#include "radar_io/link/streamer.hpp"

int main(int argc, char** argv) {
  omni::app::start_logging("radar_emulator");

  CLI::App app{"radar_emulator: streams a source as a radar link (sweep + odometry packets over TCP)"};
  std::string config_file, source_uri, listen = "127.0.0.1:7000";
  std::vector<std::string> overrides;
  double speed = 1.0;
  app.add_option("--config", config_file,
                 "YAML configuration (radar constants, the simulator, source.uri); default: the built-in defaults");
  app.add_option("--source", source_uri, "sim:SCENE.yaml | bag:FILE.bag (overrides source.uri)");
  app.add_option("--listen", listen, "HOST:PORT to serve on (port 0: any free port, printed)")->capture_default_str();
  app.add_option("--speed", speed, "pace: 1 real time, 4 four times faster, 0 as fast as the client reads")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  omni::app::add_set_option(app, overrides);
  omni::app::add_version_flag(app, "radar_emulator");
  if (const auto rc = omni::app::parse(app, argc, argv)) return *rc;

  if (!source_uri.empty()) overrides.push_back("source.uri=" + source_uri);
  omni::AppConfig config;
  std::unique_ptr<omni::Source> source;
  omni::net::Socket listener;
  omni::net::Endpoint endpoint;
  try {
    config = config_file.empty() ? omni::load_default_config(overrides) : omni::load_config(config_file, overrides);
    if (config.source_uri.empty())
      throw std::invalid_argument("no source: give --source URI" +
                                  (config_file.empty() ? "" : " or source.uri in " + config_file));
    if (config.source_uri.starts_with("tcp:"))
      throw std::invalid_argument("--source tcp: would stream a link into itself");
    endpoint = omni::net::parse_endpoint(listen);
    source = omni::open_source(config.source_uri, config);
    listener = omni::net::listen_tcp(endpoint);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  endpoint.port = omni::net::local_port(listener);
  spdlog::info("listening on {} ({} at {}x)", endpoint.str(), source->describe(), speed);

  omni::app::stop_on_signals();
  std::signal(SIGPIPE, SIG_IGN);
  omni::StreamerOptions options;
  options.speed = speed;
  omni::TcpStreamer streamer(std::move(listener), *source, options);
  try {
    streamer.run(&omni::app::stop_flag(), [](const std::string& line) { spdlog::info("{}", line); });
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", source->describe(), e.what());
    return 1;
  }
  const omni::StreamerStats& s = streamer.stats();
  spdlog::info("{}: {} frames in {} packets to {} client(s){}", omni::app::stop_flag() ? "stopped" : "stream ended",
               s.frames, s.packets, s.clients, s.lost_clients ? " (" + std::to_string(s.lost_clients) + " lost)" : "");
  return 0;
}
