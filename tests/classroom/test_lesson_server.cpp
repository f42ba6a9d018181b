// The classroom's web server at the HTTP level: the page and its files come from memory, the
// state and picture are the latest frame's, commands are validated as on standard input, and
// bad requests, a missing token and too many requests get a 4xx with a message while the
// server goes on serving.
#include "classroom/lesson_server.hpp"  // first: Eigen's headers must come before httplib's <resolv.h> (its _res macro)

#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>

#include "classroom/page_assets.hpp"

using namespace chute;

namespace {
struct Fixture {
  LiveView view;
  CommandInbox inbox{8};
  std::unique_ptr<LessonServer> server;

  explicit Fixture(ServeOptions o = {}) {
    o.port = 0;
    auto f = std::make_shared<LiveFrame>();
    f->version = 7;
    f->json = "{\"version\":7,\"mu\":0.5}\n";
    f->png = std::string("\x89PNG\r\n\x1a\n", 8) + "picture";
    view.publish(f);
    server = std::make_unique<LessonServer>(view, std::vector<const LiveView*>{&view}, inbox, o);
    server->start();
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", server->port()); }
};

std::string error_of(const httplib::Result& r) { return nlohmann::json::parse(r->body).value("error", ""); }
}  // namespace

TEST(LessonServer, ServesThePageAndItsFilesFromMemoryOnly) {
  Fixture f;
  auto c = f.client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("<canvas"), std::string::npos);
  EXPECT_EQ(r->body.find("http://"), std::string::npos) << "the page loads nothing from elsewhere";
  EXPECT_EQ(r->body.find("https://"), std::string::npos);
  for (const char* p : {"/app.js", "/client.js", "/charts.js", "/panels.js", "/style.css"}) {
    r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 200) << p;
    EXPECT_EQ(r->body, std::string(find_page_asset(p)->body)) << p;
  }
  EXPECT_EQ(c.Get("/app.js")->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  // No request names a file: paths outside the page's own are 404 with a message.
  for (const char* p : {"/etc/passwd", "/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/live.json", "/api/nothing"}) {
    r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p;
    EXPECT_FALSE(error_of(r).empty()) << p;
  }
}

TEST(LessonServer, StateAndPictureAreTheLatestFrameWith304WhenUnchanged) {
  Fixture f;
  auto c = f.client();
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(nlohmann::json::parse(r->body)["mu"].get<double>(), 0.5);
  const std::string etag = r->get_header_value("ETag");
  EXPECT_EQ(etag, "\"7\"");
  EXPECT_EQ(c.Get("/api/state", {{"If-None-Match", etag}})->status, 304);
  r = c.Get("/api/frame.png");
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(r->body.substr(0, 4), "\x89PNG");
  // A new frame is served at once, with a new tag.
  auto next = std::make_shared<LiveFrame>();
  next->version = 8;
  next->json = "{\"version\":8,\"mu\":0.8}\n";
  f.view.publish(next);
  r = c.Get("/api/state", {{"If-None-Match", etag}});
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(nlohmann::json::parse(r->body)["mu"].get<double>(), 0.8);
  EXPECT_EQ(c.Get("/api/frame.png")->status, 404) << "a frame without a picture says so";
}

TEST(LessonServer, CommandsAreValidatedAsOnStandardInput) {
  Fixture f;
  auto c = f.client();
  auto r = c.Post("/api/command", "set mu 0.8", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  auto item = f.inbox.pop();
  ASSERT_TRUE(item);
  EXPECT_EQ(item->line, "set mu 0.8");
  EXPECT_EQ(item->source, "web");
  const std::pair<const char*, const char*> bad[] = {
      {"set mu -1", "out of range"}, {"set theta 95", "out of range"}, {"set e_n x", "not a number"},
      {"fly away", "unknown command"}, {"set k_n 5", "unknown parameter"}, {"", "empty"},
      {"set mu 0.5\nquit", "one command"}};
  for (const auto& [body, why] : bad) {
    r = c.Post("/api/command", body, "text/plain");
    ASSERT_TRUE(r) << body;
    EXPECT_EQ(r->status, 400) << body;
    EXPECT_NE(error_of(r).find(why), std::string::npos) << body << ": " << error_of(r);
  }
  r = c.Post("/api/command", "quit", "text/plain");
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(error_of(r).find("terminal"), std::string::npos);
  EXPECT_FALSE(f.inbox.pop()) << "no bad command reached the flow";
  // A body beyond the bound is refused before it is read in full; the server goes on.
  r = c.Post("/api/command", std::string(100000, 'x'), "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(f.client().Get("/api/state")->status, 200);
}

TEST(LessonServer, RequestAndCommandRatesAreBounded) {
  ServeOptions o;
  o.commands_per_s = 0.01;
  o.command_burst = 3;
  Fixture f(o);
  auto c = f.client();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.Post("/api/command", "pause", "text/plain")->status, 202) << k;
  auto r = c.Post("/api/command", "resume", "text/plain");
  EXPECT_EQ(r->status, 429);
  EXPECT_NE(error_of(r).find("too many commands"), std::string::npos);
  EXPECT_EQ(c.Get("/api/state")->status, 200) << "reading goes on while commands are refused";

  ServeOptions q;
  q.requests_per_s = 0.01;
  q.request_burst = 5;
  Fixture g(q);
  auto d = g.client();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(d.Get("/api/state")->status, 200) << k;
  r = d.Get("/api/state");
  EXPECT_EQ(r->status, 429);
  EXPECT_NE(error_of(r).find("too many requests"), std::string::npos);
}

TEST(LessonServer, AFullInboxAsksToTryAgain) {
  ServeOptions o;
  o.command_burst = 100;
  Fixture f(o);
  auto c = f.client();
  for (int k = 0; k < 8; ++k) EXPECT_EQ(c.Post("/api/command", "snapshot", "text/plain")->status, 202);
  EXPECT_EQ(c.Post("/api/command", "snapshot", "text/plain")->status, 503);
  f.inbox.pop();
  EXPECT_EQ(c.Post("/api/command", "snapshot", "text/plain")->status, 202);
}

TEST(LessonServer, TokenIsRequiredWhenSet) {
  ServeOptions o;
  o.token = make_token();
  ASSERT_EQ(o.token.size(), 32u);
  Fixture f(o);
  EXPECT_NE(f.server->url().find("?token=" + o.token), std::string::npos);
  auto c = f.client();
  auto r = c.Get("/");
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(error_of(r).find("token"), std::string::npos);
  EXPECT_EQ(c.Get("/?token=" + o.token)->status, 200);
  EXPECT_EQ(c.Get("/api/state", {{"X-ChuteLab-Token", o.token}})->status, 200);
  std::string wrong = o.token;
  wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
  EXPECT_EQ(c.Get("/api/state?token=" + wrong)->status, 403);
  EXPECT_EQ(c.Post("/api/command?token=" + wrong, "pause", "text/plain")->status, 403);
  EXPECT_FALSE(f.inbox.pop());
}

TEST(LessonServer, LoopbackRefusesOtherHostsAndOtherAddressesNeedAToken) {
  Fixture f;
  auto c = f.client();
  auto r = c.Get("/", {{"Host", "attacker.example:8080"}});
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(error_of(r).find("attacker.example"), std::string::npos);
  EXPECT_EQ(c.Get("/", {{"Host", "localhost:8080"}})->status, 200);
  LiveView v;
  CommandInbox in;
  ServeOptions o;
  o.bind = "0.0.0.0";
  EXPECT_THROW(LessonServer(v, {&v}, in, o), std::invalid_argument);
  // A port in use is an error naming it.
  ServeOptions same;
  same.port = f.server->port();
  LessonServer second(v, {&v}, in, same);
  try {
    second.start();
    FAIL() << "a second server on the same port started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(same.port)), std::string::npos) << e.what();
  }
}
