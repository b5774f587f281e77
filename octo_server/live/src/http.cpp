#include "octo_server/live/http.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "http_routes.hpp"
#include "octo_server/live/http_access.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include "http_server.hpp"

namespace omni {
namespace {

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

void json_error(httplib::Response& res, int status, const std::string& why) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", why}}.dump(), "application/json");
}

// The paths of the route table asked with `method`.
std::set<std::string> paths_of(const char* method) {
  std::set<std::string> paths;
  for (const LiveRoute& r : live_route_table())
    if (std::string(r.method) == method) paths.insert(r.path);
  return paths;
}

// 405 naming the method a known path takes, 404 for an unknown path.
void unmatched(const httplib::Request& req, httplib::Response& res) {
  static const std::set<std::string> gets = paths_of("GET"), posts = paths_of("POST");
  const char* allow = gets.count(req.path) ? "GET" : posts.count(req.path) ? "POST" : nullptr;
  if (!allow) return json_error(res, 404, "no such resource: " + req.path);
  res.set_header("Allow", allow);
  json_error(res, 405, req.method + " is not allowed on " + req.path + " (use " + allow + ")");
}

HttpLimits limits_of(const HttpOptions& o) {
  HttpLimits l;
  l.read_timeout_s = o.read_timeout_s;
  l.max_connections = o.max_connections;
  return l;
}

}  // namespace

class LiveHttpServer::Impl {
 public:
  Impl(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options, const HttpOptions& http)
      : routes_(mapper, map, saver, options), options_(http), svr_(limits_of(http)) {
    svr_.set_payload_max_length(kHttpMaxBodyBytes);
    svr_.set_write_timeout(10, 0);
    routes_.set_http_facts([this] {
      const HttpConnectionCounts c = svr_.counts();
      return nlohmann::json{{"token_required", policy_ && policy_->token_required()},
                            {"max_connections", options_.max_connections},
                            {"accepted", c.accepted},
                            {"refused", c.refused},
                            {"timed_out", c.timed_out},
                            {"active", c.active},
                            {"peak", c.peak}};
    });
    for (const LiveRoute& route : live_route_table()) {
      if (!route.handle) continue;  // a stream, registered below
      auto h = handler([this, &route](const HttpRequest& r) { return route.handle(routes_, r); });
      if (std::string(route.method) == "GET")
        svr_.Get(route.path, std::move(h));
      else
        svr_.Post(route.path, std::move(h));
    }
    svr_.Get("/events", [this](const httplib::Request&, httplib::Response& res) { events(res); });
    svr_.set_pre_routing_handler(
        [this](const httplib::Request& req, httplib::Response& res) { return guard(req, res); });
    svr_.Get(".*", unmatched);
    svr_.Post(".*", unmatched);
    svr_.Put(".*", unmatched);
    svr_.Delete(".*", unmatched);
    svr_.Patch(".*", unmatched);
    svr_.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (GuardedServer::request_timed_out()) {
        res.status = 408;
        res.body.clear();
      }
      if (!res.body.empty()) return;
      std::string why = res.status == 413   ? "request body over " + std::to_string(kHttpMaxBodyBytes) + " bytes"
                        : res.status == 408 ? "request not received within http.read_timeout_s"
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
      json_error(res, 500, why);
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
    policy_.emplace(options_, host);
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

  const std::string& token() const {
    static const std::string none;
    return policy_ ? policy_->token() : none;
  }
  bool token_generated() const { return policy_ && policy_->token_generated(); }
  HttpConnectionCounts counts() const { return svr_.counts(); }

 private:
  // Before routing: CORS preflights answered, cross-origin requests and missing tokens refused
  // (and the connection closed, as a refused request's body is left unread).
  httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res) {
    const std::string origin = req.get_header_value("Origin"), host = req.get_header_value("Host"),
                      authorization = req.get_header_value("Authorization"), token = req.get_param_value("token");
    const AccessRequest a{req.method, origin, host, authorization, token};
    const LiveRoute* route = find_live_route(req.method, req.path);
    const AccessDecision d = req.method == "OPTIONS" ? policy_->preflight(a)
                                                     : policy_->check(a, route ? route->access : RouteAccess::ReadOnly);
    for (const auto& [name, value] : d.headers) res.set_header(name, value);
    if (d.status == 0) return httplib::Server::HandlerResponse::Unhandled;
    if (d.status == 204)
      res.status = 204;
    else
      json_error(res, d.status, d.reason);
    GuardedServer::close_after_reply();
    return httplib::Server::HandlerResponse::Handled;
  }

  LiveRoutes routes_;
  HttpOptions options_;
  std::optional<AccessPolicy> policy_;
  GuardedServer svr_;
  bool bound_ = false;
  std::atomic<bool> listening_done_{false};
  std::thread thread_;
  std::mutex tick_mutex_;
  std::condition_variable tick_cv_;
  bool ticking_stop_ = false;
  std::thread ticker_;
};

LiveHttpServer::LiveHttpServer(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options,
                               const HttpOptions& http)
    : impl_(std::make_unique<Impl>(mapper, map, saver, options, http)) {}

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
const std::string& LiveHttpServer::token() const {
  return impl_->token();
}
bool LiveHttpServer::token_generated() const {
  return impl_->token_generated();
}
HttpConnectionCounts LiveHttpServer::connection_counts() const {
  return impl_->counts();
}

}  // namespace omni
