#include "octo_server/live/http.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

#include "http_routes.hpp"

namespace omni {
namespace {

const std::set<std::string> kGetPaths = {"/status",    "/map.bt",     "/map.ot",   "/map.pcd",
                                         "/slice.pgm", "/slice.yaml", "/occupancy"};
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
    svr_.new_task_queue = [] { return new httplib::ThreadPool(4); };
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

 private:
  LiveRoutes routes_;
  httplib::Server svr_;
  bool bound_ = false;
  std::atomic<bool> listening_done_{false};
  std::thread thread_;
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
