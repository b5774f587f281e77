// Who may call the live HTTP API (issue 18 item 6): beyond loopback every route that changes the
// map or writes files needs the token (none, a wrong one and the right one tried on each),
// read-only routes too with http.read_requires_token; loopback stays open unless http.token is
// set; cross-origin requests are refused unless http.cors_origin allows them (preflight included).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "octo_server/live/http_access.hpp"
#include "support/live_http_fixture.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kToken = "s3cret-token-for-the-tests";

struct Call {
  const char* method;
  const char* path;
  const char* body;  // POST body
};
const std::vector<Call> kMutating = {
    {"POST", "/save", ""}, {"POST", "/reset", ""}, {"POST", "/clear_bbox", R"({"min": [0, 0, 0], "max": [3, 3, 1]})"}};
const std::vector<Call> kReadOnly = {{"GET", "/status", ""},
                                     {"GET", "/map.bt", ""},
                                     {"GET", "/map.ot", ""},
                                     {"GET", "/map.pcd", ""},
                                     {"GET", "/slice.pgm", ""},
                                     {"GET", "/slice.yaml", ""},
                                     {"GET", "/occupancy?x=1.01&y=2.01&z=0.11", ""},
                                     {"GET", "/slice.png", ""},
                                     {"GET", "/voxels.bin", ""},
                                     {"GET", "/path.json", ""}};

class LiveAccess : public test::LiveServerFixture {
 protected:
  // The status of `call` with these headers (-1: no answer).
  int status_of(const Call& call, const httplib::Headers& headers = {}, const std::string& query = "") {
    httplib::Client client("127.0.0.1", port_);
    client.set_read_timeout(60, 0);
    std::string path = call.path + query;
    auto res = std::string(call.method) == "GET" ? client.Get(path.c_str(), headers)
                                                 : client.Post(path.c_str(), headers, call.body, "application/json");
    if (!res) return -1;
    last_ = *res;
    return res->status;
  }
  static httplib::Headers bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }
  httplib::Response last_;
};

// Files written by saves into the map folder.
std::size_t saved_files(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir / "maps")) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST_F(LiveAccess, BeyondLoopbackEveryMutatingRouteNeedsTheToken) {
  start("0.0.0.0", {"http.token=" + kToken});
  ASSERT_EQ(http_->token(), kToken);
  for (const Call& call : kMutating) {
    SCOPED_TRACE(call.path);
    EXPECT_EQ(status_of(call), 401);
    EXPECT_NE(last_.body.find("needs the token"), std::string::npos) << last_.body;
    EXPECT_EQ(last_.get_header_value("WWW-Authenticate"), "Bearer");
    EXPECT_EQ(status_of(call, bearer("not-the-token-at-all")), 401);
    EXPECT_NE(last_.body.find("wrong token"), std::string::npos) << last_.body;
    EXPECT_EQ(status_of(call, bearer(kToken + "x")), 401);                    // longer
    EXPECT_EQ(status_of(call, bearer(kToken.substr(0, 10))), 401);            // a prefix
    EXPECT_EQ(status_of(call, {{"Authorization", "Basic " + kToken}}), 401);  // another scheme
    EXPECT_EQ(saved_files(dir_), 0u);                                         // nothing refused wrote a file
  }
  // Refused resets and clears left the known voxel in place.
  const auto occupied = [&] {
    return map_->read([](const RadarMap& m) {
      const octomap::OcTreeNode* n = m.tree().search(1.01, 2.01, 0.11);
      return n && m.tree().isNodeOccupied(n);
    });
  };
  EXPECT_TRUE(occupied());
  for (const Call& call : kMutating) {
    SCOPED_TRACE(call.path);
    EXPECT_EQ(status_of(call, bearer(kToken)), 200) << last_.body;
  }
  EXPECT_GT(saved_files(dir_), 0u);
  EXPECT_FALSE(occupied());  // reset
  // The query parameter (EventSource cannot send headers) works as the header does.
  EXPECT_EQ(status_of(kMutating[1], {}, "?token=" + kToken), 200);
  EXPECT_EQ(status_of(kMutating[1], {}, "?token=wrong-wrong-wrong"), 401);
}

TEST_F(LiveAccess, ReadOnlyRoutesStayOpenBeyondLoopbackByDefault) {
  start("0.0.0.0", {"http.token=" + kToken});
  for (const Call& call : kReadOnly) {
    SCOPED_TRACE(call.path);
    EXPECT_EQ(status_of(call), 200);
    EXPECT_EQ(status_of(call, bearer("wrong-token-0123456789")), 200);  // not checked where not needed
    EXPECT_EQ(status_of(call, bearer(kToken)), 200);
  }
  httplib::Client client("127.0.0.1", port_);
  auto status = client.Get("/status");
  ASSERT_TRUE(status);
  const nlohmann::json j = nlohmann::json::parse(status->body);
  EXPECT_EQ(j["http"]["token_required"], true);
  EXPECT_EQ(status->body.find(kToken), std::string::npos);  // never shown
}

TEST_F(LiveAccess, ReadRequiresTokenGuardsTheReadOnlyRoutesToo) {
  start("0.0.0.0", {"http.token=" + kToken, "http.read_requires_token=true"});
  for (const Call& call : kReadOnly) {
    SCOPED_TRACE(call.path);
    EXPECT_EQ(status_of(call), 401);
    EXPECT_EQ(status_of(call, bearer("wrong-token-0123456789")), 401);
    EXPECT_EQ(status_of(call, bearer(kToken)), 200);
    EXPECT_EQ(
        status_of(call, {},
                  std::string(std::string(call.path).find('?') == std::string::npos ? "?" : "&") + "token=" + kToken),
        200);
  }
}

// The viewer page's shell holds no map data: it loads without the token, then its data routes need it.
TEST_F(LiveAccess, TheViewerPageLoadsWithoutTheTokenItsDataDoesNot) {
  start("0.0.0.0", {"http.token=" + kToken, "http.read_requires_token=true"});
  EXPECT_EQ(status_of({"GET", "/", ""}), 200);
  EXPECT_EQ(status_of({"GET", "/voxels.bin", ""}), 401);
  EXPECT_EQ(status_of({"GET", "/voxels.bin", ""}, bearer(kToken)), 200);
}

TEST_F(LiveAccess, WithoutAConfiguredTokenOneIsGeneratedBeyondLoopback) {
  start("0.0.0.0");
  EXPECT_TRUE(http_->token_generated());
  const std::string token = http_->token();
  EXPECT_EQ(token.size(), 64u);
  EXPECT_EQ(status_of(kMutating[1]), 401);
  EXPECT_EQ(status_of(kMutating[1], bearer(token)), 200);
}

TEST_F(LiveAccess, LoopbackStaysOpenUnlessATokenIsSet) {
  start("127.0.0.1");
  EXPECT_EQ(http_->token(), "");
  for (const Call& call : kMutating) EXPECT_EQ(status_of(call), 200) << call.path;
}

TEST_F(LiveAccess, LoopbackWithATokenSetNeedsIt) {
  start("127.0.0.1", {"http.token=" + kToken});
  for (const Call& call : kMutating) {
    SCOPED_TRACE(call.path);
    EXPECT_EQ(status_of(call), 401);
    EXPECT_EQ(status_of(call, bearer("wrong-token-0123456789")), 401);
    EXPECT_EQ(status_of(call, bearer(kToken)), 200);
  }
  EXPECT_EQ(status_of(kReadOnly[0]), 200);
}

TEST_F(LiveAccess, CrossOriginRequestsAreRefusedUnlessAllowed) {
  start("0.0.0.0", {"http.token=" + kToken});
  const httplib::Headers evil = {{"Origin", "http://evil.example"}};
  EXPECT_EQ(status_of(kReadOnly[0], evil), 403);
  EXPECT_NE(last_.body.find("cross-origin"), std::string::npos) << last_.body;
  httplib::Headers evil_with_token = evil;
  evil_with_token.emplace("Authorization", "Bearer " + kToken);
  EXPECT_EQ(status_of(kMutating[1], evil_with_token), 403);  // the token does not make another origin welcome
  EXPECT_EQ(last_.get_header_value("Access-Control-Allow-Origin"), "");
  // The server's own pages send their Origin too: same origin is not cross-origin.
  const httplib::Headers own = {{"Origin", "http://127.0.0.1:" + std::to_string(port_)}};
  EXPECT_EQ(status_of(kReadOnly[0], own), 200);
  // A preflight from another origin is refused as well.
  httplib::Client client("127.0.0.1", port_);
  auto pre = client.Options("/save", evil);
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 403);
}

TEST_F(LiveAccess, AnAllowedOriginGetsTheCorsHeadersAndItsPreflight) {
  const std::string laptop = "http://laptop.local:8080";
  start("0.0.0.0", {"http.token=" + kToken, "http.cors_origin=" + laptop});
  httplib::Client client("127.0.0.1", port_);
  auto pre = client.Options("/save", {{"Origin", laptop},
                                      {"Access-Control-Request-Method", "POST"},
                                      {"Access-Control-Request-Headers", "authorization"}});
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_EQ(pre->get_header_value("Access-Control-Allow-Origin"), laptop);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Headers").find("Authorization"), std::string::npos);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  httplib::Headers from_laptop = {{"Origin", laptop}};
  EXPECT_EQ(status_of(kReadOnly[0], from_laptop), 200);
  EXPECT_EQ(last_.get_header_value("Access-Control-Allow-Origin"), laptop);
  EXPECT_EQ(status_of(kMutating[1], from_laptop), 401);                      // allowed origin, still no token
  EXPECT_EQ(last_.get_header_value("Access-Control-Allow-Origin"), laptop);  // so its page can read why
  from_laptop.emplace("Authorization", "Bearer " + kToken);
  EXPECT_EQ(status_of(kMutating[1], from_laptop), 200);
  EXPECT_EQ(status_of(kReadOnly[0], {{"Origin", "http://other.local:8080"}}), 403);
}

TEST(HttpAccess, TokensAreRandomHexAndComparedWhole) {
  const std::string a = generate_token(), b = generate_token();
  EXPECT_EQ(a.size(), 64u);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_TRUE(tokens_equal(a, a));
  EXPECT_FALSE(tokens_equal(a, b));
  EXPECT_FALSE(tokens_equal(a, a.substr(0, 63)));
  EXPECT_FALSE(tokens_equal(a, a + "0"));
  EXPECT_FALSE(tokens_equal("", a));
  std::string flipped = a;
  flipped[63] = flipped[63] == '0' ? '1' : '0';
  EXPECT_FALSE(tokens_equal(a, flipped));
}

TEST(HttpAccess, LoopbackHostsAreRecognised) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "::1", "localhost", "LOCALHOST"})
    EXPECT_TRUE(is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "192.168.1.20", "::", "10.0.0.1", "robot.local", ""})
    EXPECT_FALSE(is_loopback_host(h)) << h;
}

TEST(HttpAccess, BadHttpKeysAreErrorsNamingTheKey) {
  const std::string config = std::string(OMNI_SOURCE_DIR) + "/config/default.yaml";
  const auto error_of = [&](const std::string& set) -> std::string {
    try {
      load_config(config, {set});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  for (const char* set : {"http.token=short", "http.token=has spaces in it, many", "http.cors_origin=laptop:8080",
                          "http.cors_origin=http://laptop/path", "http.max_connections=0", "http.read_timeout_s=0"}) {
    const std::string why = error_of(set);
    const std::string key = std::string(set).substr(0, std::string(set).find('='));
    EXPECT_NE(why.find(key), std::string::npos) << set << ": " << why;
  }
  const AppConfig ok = load_config(config, {"http.token=" + kToken, "http.cors_origin=\"*\"", "http.max_connections=3",
                                            "http.read_timeout_s=2.5", "http.read_requires_token=true"});
  EXPECT_EQ(ok.http.token, kToken);
  EXPECT_EQ(ok.http.cors_origin, "*");
  EXPECT_EQ(ok.http.max_connections, 3);
  EXPECT_EQ(ok.http.read_timeout_s, 2.5);
  EXPECT_TRUE(ok.http.read_requires_token);
  EXPECT_EQ(config_keys_help().find(kToken), std::string::npos);
}

}  // namespace
}  // namespace omni
