#include "octo_server/live/http.hpp"

#include <atomic>
#include <chrono>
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
      auto h = handler([this, &route](const HttpRequest& r) { return route.handle(routes_, r); });
      if (std::string(route.method) == "GET")
        svr_.Get(route.path, std::move(h));
      else
        svr_.Post(route.path, std::move(h));
    }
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
  }

  void stop() {
    if (!thread_.joinable()) return;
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
