#include "octo_server/live/http.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "http_routes.hpp"

namespace omni {
namespace {

const std::set<std::string> kGetPaths = {"/status",    "/map.bt",     "/map.ot",    "/map.pcd",
                                         "/slice.pgm", "/slice.yaml", "/occupancy", "/",
                                         "/slice.png", "/voxels.bin", "/path.json", "/events"};

// The event stream's pace: the map version is looked at every kEventPoll; a `map` event (coalescing
// every version since the last one) goes out at most every kMapEventInterval, `status` every
// kStatusEventInterval while a client listens.
constexpr auto kEventPoll = std::chrono::milliseconds(50);
constexpr auto kMapEventInterval = std::chrono::milliseconds(200);
constexpr auto kStatusEventInterval = std::chrono::milliseconds(1000);
// How long one event-stream handler waits for events before it looks at the connection again.
constexpr auto kEventWait = std::chrono::milliseconds(500);

long long epoch_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
const std::set<std::string> kPostPaths = {"/save", "/reset", "/clear_bbox"};

// Adapts a route (which returns its reply or throws HttpError) to an httplib handler.
httplib::Server::Handler handler(std::function<HttpReply(const HttpRequest&)> route) {
  return [route = std::move(route)](const httplib::Request& req, httplib::Response& res) {
    HttpRequest r;
    r.body = req.body;
    for (const auto& [key, value] : req.params) r.params.emplace(key, value);
    HttpReply reply;
    try {
      reply = route(r);
    } catch (const HttpError& e) {
      reply = json_reply(e.status(), {{"error", e.what()}});
    }
    res.status = reply.status;
    for (const auto& [name, value] : reply.headers) res.set_header(name, value);
    res.set_content(std::move(reply.body), reply.content_type.c_str());
  };
}

// 405 for a known path asked with the other method, 404 otherwise.
void unmatched(const httplib::Request& req, httplib::Response& res, const std::set<std::string>& other_method,
               const char* allow) {
  if (other_method.count(req.path)) {
    res.status = 405;
    res.set_header("Allow", allow);
    res.set_content(
        nlohmann::json{{"error", req.method + " is not allowed on " + req.path + " (use " + allow + ")"}}.dump(),
        "application/json");
  } else {
    res.status = 404;
    res.set_content(nlohmann::json{{"error", "no such resource: " + req.path}}.dump(), "application/json");
  }
}

}  // namespace

class LiveHttpServer::Impl {
 public:
  Impl(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options)
      : routes_(mapper, map, saver, options) {
    // Four workers for requests besides one for each event stream, which holds its worker.
    svr_.new_task_queue = [] { return new httplib::ThreadPool(4 + kEventMaxClients); };
    svr_.set_payload_max_length(kHttpMaxBodyBytes);
    svr_.set_read_timeout(5, 0);
    svr_.set_write_timeout(10, 0);
    svr_.Get("/status", handler([this](const HttpRequest& r) { return routes_.status(r); }));
    svr_.Get("/map.bt", handler([this](const HttpRequest& r) { return routes_.map_file(r, MapFile::Bt); }));
    svr_.Get("/map.ot", handler([this](const HttpRequest& r) { return routes_.map_file(r, MapFile::Ot); }));
    svr_.Get("/map.pcd", handler([this](const HttpRequest& r) { return routes_.map_file(r, MapFile::Pcd); }));
    svr_.Get("/slice.pgm", handler([this](const HttpRequest& r) { return routes_.map_file(r, MapFile::SlicePgm); }));
    svr_.Get("/slice.yaml", handler([this](const HttpRequest& r) { return routes_.map_file(r, MapFile::SliceYaml); }));
    svr_.Get("/occupancy", handler([this](const HttpRequest& r) { return routes_.occupancy(r); }));
    svr_.Get("/", handler([this](const HttpRequest& r) { return routes_.page(r); }));
    svr_.Get("/slice.png", handler([this](const HttpRequest& r) { return routes_.slice_png(r); }));
    svr_.Get("/voxels.bin", handler([this](const HttpRequest& r) { return routes_.voxels(r); }));
    svr_.Get("/path.json", handler([this](const HttpRequest& r) { return routes_.path(r); }));
    svr_.Get("/events", [this](const httplib::Request&, httplib::Response& res) { events(res); });
    svr_.Post("/save", handler([this](const HttpRequest& r) { return routes_.save(r); }));
    svr_.Post("/reset", handler([this](const HttpRequest& r) { return routes_.reset(r); }));
    svr_.Post("/clear_bbox", handler([this](const HttpRequest& r) { return routes_.clear_bbox(r); }));
    svr_.Get(".*",
             [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res, kPostPaths, "POST"); });
    svr_.Post(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res, kGetPaths, "GET"); });
    // Other methods: 405 naming the one a known path takes, 404 for an unknown path.
    const auto other = [](const httplib::Request& req, httplib::Response& res) {
      if (kGetPaths.count(req.path))
        unmatched(req, res, kGetPaths, "GET");
      else
        unmatched(req, res, kPostPaths, "POST");
    };
    svr_.Put(".*", other);
    svr_.Delete(".*", other);
    svr_.Patch(".*", other);
    svr_.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return;
      std::string why = res.status == 413 ? "request body over " + std::to_string(kHttpMaxBodyBytes) + " bytes"
                                          : "request refused (" + std::to_string(res.status) + ") on " + req.path;
      if (res.status == 400 && req.method == "POST" && !req.has_header("Content-Length") &&
          !req.has_header("Transfer-Encoding"))
        why += ": a POST needs a Content-Length (send an empty body, e.g. curl -d '')";
      res.set_content(nlohmann::json{{"error", why}}.dump(), "application/json");
    });
    svr_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
      std::string why = "internal error";
      try {
        if (ep) std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        why = e.what();
      } catch (...) {
      }
      res.status = 500;
      res.set_content(nlohmann::json{{"error", why}}.dump(), "application/json");
    });
  }

  // GET /events: a server-sent event stream (octo_server/live/http.hpp), 503 when too many listen.
  void events(httplib::Response& res) {
    EventHub& hub = routes_.events();
    std::shared_ptr<EventHub::Client> client = hub.subscribe();
    if (!client) {
      res.status = 503;
      res.set_header("Retry-After", "5");
      res.set_content(
          nlohmann::json{{"error", "too many event streams (at most " + std::to_string(kEventMaxClients) + ")"}}.dump(),
          "application/json");
      return;
    }
    // The greeting: the current map version and status, so a new page starts at once.
    hub.send(*client, "map", nlohmann::json{{"version", routes_.map_version()}, {"changed_ms", nullptr}}.dump());
    hub.send(*client, "status", routes_.status_json().dump());
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [&hub, client](std::size_t, httplib::DataSink& sink) {
          const std::optional<std::string> chunk = hub.next(*client, kEventWait);
          if (!chunk) return false;  // dropped as slow, or the server stops
          return chunk->empty() || sink.write(chunk->data(), chunk->size());
        },
        [&hub, client](bool) { hub.unsubscribe(client); });
  }

  // Announces map versions and status to the event streams until stop().
  void tick() {
    using Clock = std::chrono::steady_clock;
    unsigned long announced = routes_.map_version();
    std::optional<long long> changed_ms;  // when a version after `announced` was first seen
    Clock::time_point last_map = Clock::now(), last_status = Clock::now();
    std::unique_lock lock(tick_mutex_);
    while (!tick_cv_.wait_for(lock, kEventPoll, [this] { return ticking_stop_; })) {
      const auto now = Clock::now();
      const unsigned long version = routes_.map_version();
      if (version != announced && !changed_ms) changed_ms = epoch_ms();
      EventHub& hub = routes_.events();
      if (changed_ms && now - last_map >= kMapEventInterval) {
        hub.publish("map", nlohmann::json{{"version", version}, {"changed_ms", *changed_ms}}.dump());
        announced = version;
        changed_ms.reset();
        last_map = now;
      }
      if (now - last_status >= kStatusEventInterval) {
        if (hub.clients() > 0) hub.publish("status", routes_.status_json().dump());
        last_status = now;
      }
    }
  }

  std::uint16_t bind(const std::string& host, std::uint16_t port) {
    const int bound = port == 0 ? svr_.bind_to_any_port(host) : (svr_.bind_to_port(host, port) ? port : -1);
    if (bound <= 0)
      throw std::runtime_error("--http " + host + ":" + std::to_string(port) +
                               ": cannot bind (address in use or not local?)");
    bound_ = true;
    return static_cast<std::uint16_t>(bound);
  }

  void start() {
    if (!bound_) throw std::logic_error("LiveHttpServer::start before bind");
    if (thread_.joinable()) return;
    thread_ = std::thread([this] {
      svr_.listen_after_bind();
      listening_done_ = true;
    });
    ticker_ = std::thread([this] { tick(); });
  }

  void stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(tick_mutex_);
      ticking_stop_ = true;
    }
    tick_cv_.notify_all();
    ticker_.join();
    routes_.events().close();  // event streams end, so that the workers can be joined
    // stop() before the listener runs does nothing: repeat until the listener has returned.
    while (!listening_done_) {
      svr_.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    thread_.join();
  }

 private:
  LiveRoutes routes_;
  httplib::Server svr_;
  bool bound_ = false;
  std::atomic<bool> listening_done_{false};
  std::thread thread_;
  std::mutex tick_mutex_;
  std::condition_variable tick_cv_;
  bool ticking_stop_ = false;
  std::thread ticker_;
};

LiveHttpServer::LiveHttpServer(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options)
    : impl_(std::make_unique<Impl>(mapper, map, saver, options)) {}

LiveHttpServer::~LiveHttpServer() {
  stop();
}

std::uint16_t LiveHttpServer::bind(const std::string& host, std::uint16_t port) {
  return impl_->bind(host, port);
}
void LiveHttpServer::start() {
  impl_->start();
}
void LiveHttpServer::stop() {
  impl_->stop();
}

}  // namespace omni
