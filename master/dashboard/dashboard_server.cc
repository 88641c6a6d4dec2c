#include "master/dashboard/dashboard_server.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <httplib.h>
#include <spdlog/spdlog.h>

#include "common/input_error.h"
#include "master/dashboard/dashboard_assets.h"
#include "master/dashboard/dashboard_urls.h"
#include "master/dashboard/run_json.h"
#include "master/store/sqlite.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using httplib::Request;
using httplib::Response;

constexpr auto kStreamInterval = std::chrono::milliseconds(2000);  // an event at least this often
constexpr auto kMinStreamInterval = std::chrono::milliseconds(1000);  // ... and at most

void SendJson(Response& res, const nlohmann::json& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void SendError(Response& res, int status, const std::string& message) {
  SendJson(res, {{"error", message}, {"status", status}}, status);
}

std::string NewToken() {
  std::random_device device;  // /dev/urandom
  std::string token;
  for (int i = 0; i < 4; ++i)
    token += fmt::format("{:08x}", device());
  return token;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A request's token: ?token=, else the cookie the page got with it.
std::string RequestToken(const Request& req) {
  if (req.has_param("token"))
    return req.get_param_value("token");
  const std::string cookies = req.get_header_value("Cookie");
  static const std::regex kCookie("(?:^|;\\s*)molecube_token=([0-9a-f]+)");
  std::smatch match;
  return std::regex_search(cookies, match, kCookie) ? match[1].str() : "";
}

}  // namespace

HttpAddress ParseHttpAddress(const std::string& text) {
  HttpAddress address;
  const size_t colon = text.rfind(':');
  std::string port = text;
  if (colon != std::string::npos) {
    port = text.substr(colon + 1);
    if (colon > 0)
      address.host = text.substr(0, colon);
  }
  if (address.host.size() > 2 && address.host.front() == '[' && address.host.back() == ']')
    address.host = address.host.substr(1, address.host.size() - 2);
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), address.port);
  if (ec != std::errc() || end != port.data() + port.size() || address.port < 0 ||
      address.port > 65535) {
    throw InputError(fmt::format(
        "--http {}: the port '{}' is not a number in [0, 65535] (ADDR:PORT, :PORT or PORT)", text,
        port));
  }
  if (address.host.empty())
    throw InputError(fmt::format("--http {}: no address before the ':'", text));
  return address;
}

bool IsLoopbackHost(const std::string& host) {
  return host == "localhost" || host == "::1" || host.starts_with("127.");
}

DashboardServer::DashboardServer(DashboardOptions options)
    : options_(std::move(options)),
      server_(std::make_unique<httplib::Server>()),
      replays_(std::make_unique<ReplayCache>(options_.sim_executable, options_.replay_cache)) {}

DashboardServer::~DashboardServer() {
  Stop();
}

void CheckHttpAddress(const HttpAddress& address, bool allow_remote) {
  if (!IsLoopbackHost(address.host) && !allow_remote) {
    throw InputError(fmt::format(
        "--http {}:{} is beyond loopback: anyone who reaches it could read the run; add "
        "--http-remote to serve it there, with a token in the URL",
        address.host, address.port));
  }
}

void DashboardServer::Start() {
  const std::string& host = options_.address.host;
  CheckHttpAddress(options_.address, options_.allow_remote);
  if (!IsLoopbackHost(host))
    token_ = NewToken();
  // The pool: every event stream holds a thread while it is open, so there
  // are always threads left for the page's other requests.
  const int threads = options_.max_streams + 4;
  server_->new_task_queue = [threads] {
    // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): httplib takes and deletes it
    return new httplib::ThreadPool(static_cast<size_t>(threads));
  };
  server_->set_keep_alive_max_count(100);
  server_->set_payload_max_length(size_t{64} * 1024);
  Routes();
  port_ = options_.address.port == 0
              ? server_->bind_to_any_port(host)
              : (server_->bind_to_port(host, options_.address.port) ? options_.address.port : -1);
  if (port_ <= 0) {
    throw std::runtime_error(
        fmt::format("the dashboard cannot listen on {}:{} (in use, or not an address of this "
                    "host)",
                    host, options_.address.port));
  }
  thread_ = std::thread([this] {
    server_->listen_after_bind();
  });
}

void DashboardServer::Stop() {
  if (stopping_.exchange(true))
    return;
  idle_.Stop();
  for (LiveStatus* live : options_.live) {
    if (live)
      live->Stop();
  }
  if (options_.campaign)
    options_.campaign->Stop();
  server_->stop();
  if (thread_.joinable())
    thread_.join();
}

std::vector<std::string> DashboardServer::urls(bool with_token) const {
  std::vector<std::string> out;
  for (const std::string& host : ReachableHosts(options_.address.host)) {
    const std::string bracketed = host.find(':') != std::string::npos ? "[" + host + "]" : host;
    out.push_back(fmt::format("http://{}:{}/{}", bracketed, port_,
                              with_token && !token_.empty() ? "?token=" + token_ : ""));
  }
  return out;
}

std::string DashboardServer::url() const {
  return urls(/*with_token=*/true).front();
}

const std::string& DashboardServer::RunDir(const std::string& index_text) const {
  size_t index = 0;
  const auto [end, ec] =
      std::from_chars(index_text.data(), index_text.data() + index_text.size(), index);
  if (ec != std::errc() || end != index_text.data() + index_text.size())
    throw std::out_of_range(index_text);
  return options_.run_dirs.at(index);
}

LiveStatus* DashboardServer::LiveOf(size_t index) const {
  return index < options_.live.size() ? options_.live[index] : nullptr;
}

nlohmann::json DashboardServer::AllStatuses() const {
  nlohmann::json runs = nlohmann::json::array();
  for (size_t i = 0; i < options_.run_dirs.size(); ++i) {
    const LiveStatus* source = LiveOf(i);
    const LiveSnapshot live = source ? source->Get() : LiveSnapshot{};
    try {
      nlohmann::json status = RunStatusJson(options_.run_dirs[i], source ? &live : nullptr);
      status["index"] = i;
      runs.push_back(std::move(status));
    } catch (const std::exception& e) {
      runs.push_back({{"index", i}, {"run_dir", options_.run_dirs[i]}, {"error", e.what()}});
    }
  }
  return runs;
}

void DashboardServer::Routes() {
  GuardRoutes();
  PageRoutes();
  ApiRoutes();
  EventRoutes();
}

void DashboardServer::GuardRoutes() {
  httplib::Server& s = *server_;
  // Every request: the token first, when there is one.
  s.set_pre_routing_handler([this](const Request& req, Response& res) {
    if (token_.empty())
      return httplib::Server::HandlerResponse::Unhandled;
    if (RequestToken(req) != token_) {
      SendError(res, 401, "this dashboard needs its token: open the URL the master printed");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_param("token")) {
      res.set_header("Set-Cookie",
                     fmt::format("molecube_token={}; HttpOnly; SameSite=Strict; Path=/", token_));
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.set_exception_handler([](const Request& req, Response& res, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::out_of_range&) {
      SendError(res, 404, fmt::format("{}: no such run", req.path));
    } catch (const InputError& e) {
      SendError(res, 404, e.what());
    } catch (const std::exception& e) {
      spdlog::warn("dashboard: {} {}: {}", req.method, req.path, e.what());
      SendError(res, 500, e.what());
    }
  });
  s.set_error_handler([](const Request& req, Response& res) {
    if (res.status == 404 && res.body.empty())
      SendError(res, 404, fmt::format("{}: not found", req.path));
    else if (res.body.empty())
      SendError(res, res.status, "bad request");
  });
  // The API is read-only: any other method is refused.
  const auto refuse = [](const Request& req, Response& res) {
    res.set_header("Allow", "GET");
    SendError(res, 405,
              fmt::format("{} {}: the dashboard is read-only (GET)", req.method, req.path));
  };
  s.Post(".*", refuse);
  s.Put(".*", refuse);
  s.Delete(".*", refuse);
  s.Patch(".*", refuse);
  s.Options(".*", refuse);
}

void DashboardServer::PageRoutes() {
  httplib::Server& s = *server_;
  for (const DashboardAsset& asset : DashboardAssets()) {
    s.Get(std::string(asset.path), [&asset](const Request&, Response& res) {
      res.set_content(std::string(asset.body), std::string(asset.content_type));
    });
  }
  s.Get("/favicon.ico", [](const Request&, Response& res) {
    res.status = 204;
  });
  // Chart.js and three.js from Debian's packages (libjs-chart.js, libjs-three).
  const std::vector<std::pair<std::string, std::string>> vendor = {
      {"/vendor/chart.min.js", "chart.js/chart.min.js"},
      {"/vendor/three.min.js", "three/three.min.js"}};
  for (const auto& [path, file] : vendor) {
    s.Get(path, [this, file = file](const Request&, Response& res) {
      const fs::path on_disk = fs::path(options_.javascript_dir) / file;
      if (!fs::exists(on_disk)) {
        SendError(res, 404,
                  fmt::format("{} is missing: install Debian's libjs-chart.js and libjs-three",
                              on_disk.string()));
        return;
      }
      res.set_header("Cache-Control", "max-age=3600");
      res.set_content(ReadFile(on_disk), "application/javascript");
    });
  }
}

void DashboardServer::ApiRoutes() {
  httplib::Server& s = *server_;
  s.Get("/api/status", [this](const Request&, Response& res) {
    nlohmann::json runs = AllStatuses();
    SendJson(res, runs.empty() ? nlohmann::json::object() : runs.front());
  });
  s.Get("/api/runs", [this](const Request&, Response& res) {
    SendJson(res, AllStatuses());
  });
  s.Get(R"(/api/runs/(\d+)/status)", [this](const Request& req, Response& res) {
    const std::string& dir = RunDir(req.matches[1]);
    const LiveStatus* source = LiveOf(std::stoul(req.matches[1]));
    const LiveSnapshot live = source ? source->Get() : LiveSnapshot{};
    SendJson(res, RunStatusJson(dir, source ? &live : nullptr));
  });
  // null when the runs are not a live campaign: the page asks every time.
  s.Get("/api/campaign", [this](const Request&, Response& res) {
    SendJson(res, options_.campaign ? CampaignJson(options_.campaign->Get()) : nullptr);
  });
  s.Get(R"(/api/runs/(\d+)/generations)", [this](const Request& req, Response& res) {
    SendJson(res, GenerationsJson(RunDir(req.matches[1])));
  });
  s.Get(R"(/api/runs/(\d+)/operators)", [this](const Request& req, Response& res) {
    SendJson(res, OperatorsJson(RunDir(req.matches[1])));
  });
  s.Get(R"(/api/runs/(\d+)/config)", [this](const Request& req, Response& res) {
    SendJson(res, ConfigJson(RunDir(req.matches[1])));
  });
  s.Get(R"(/api/runs/(\d+)/workers)", [this](const Request& req, Response& res) {
    RunDir(req.matches[1]);
    const LiveStatus* source = LiveOf(std::stoul(req.matches[1]));
    SendJson(res, source ? WorkersJson(source->Get().worker_rows) : nlohmann::json::array());
  });
  s.Get(R"(/api/runs/(\d+)/replay/(\d+))", [this](const Request& req, Response& res) {
    const std::string& dir = RunDir(req.matches[1]);
    res.set_header("Cache-Control", "no-store");
    res.set_content(replays_->Get(dir, std::stoi(req.matches[2])), "application/json");
  });
  s.Get(R"(/api/runs/(\d+)/images)", [this](const Request& req, Response& res) {
    const fs::path images = fs::path(RunDir(req.matches[1])) / "images";
    nlohmann::json names = nlohmann::json::array();
    if (fs::is_directory(images)) {
      std::vector<std::string> files;
      for (const fs::directory_entry& e : fs::directory_iterator(images)) {
        if (e.path().extension() == ".png")
          files.push_back(e.path().filename().string());
      }
      std::sort(files.begin(), files.end());
      names = files;
    }
    SendJson(res, names);
  });
  s.Get(R"(/api/runs/(\d+)/images/([A-Za-z0-9_-]+\.png))",
        [this](const Request& req, Response& res) {
          const fs::path file = fs::path(RunDir(req.matches[1])) / "images" / req.matches[2].str();
          if (!fs::is_regular_file(file)) {
            SendError(res, 404, fmt::format("{}: no such image", req.path));
            return;
          }
          res.set_content(ReadFile(file), "image/png");
        });
}

void DashboardServer::EventRoutes() {
  httplib::Server& s = *server_;
  // Server-Sent Events: every run's status whenever the live run publishes
  // (at least every 2 s), bounded in number, ended at shutdown.
  s.Get("/api/events", [this](const Request&, Response& res) {
    if (streams_.fetch_add(1) >= options_.max_streams) {
      --streams_;
      SendError(res, 503, fmt::format("already {} event streams open", options_.max_streams));
      return;
    }
    auto version = std::make_shared<uint64_t>(0);
    auto first = std::make_shared<bool>(true);
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, version, first](size_t, httplib::DataSink& sink) {
          const LiveStatus& source = options_.campaign ? *options_.campaign
                                     : LiveOf(0)       ? *LiveOf(0)
                                                       : idle_;
          // At most one event per kMinStreamInterval (each reads every
          // run's run.db), at least one per kStreamInterval; at shutdown the
          // last state (finished, interrupted) still goes out, then the end.
          bool running = true;
          if (!*first) {
            running = source.Pause(kMinStreamInterval) &&
                      source.WaitNewer(*version, kStreamInterval - kMinStreamInterval);
          }
          *first = false;
          const uint64_t now = source.Get().version;
          if (running || now != *version) {
            *version = now;
            std::string event = "event: status\ndata: " + AllStatuses().dump() + "\n\n";
            if (options_.campaign)
              event += "event: campaign\ndata: " + CampaignJson(options_.campaign->Get()).dump() +
                       "\n\n";
            if (!sink.write(event.data(), event.size()))
              return false;
          }
          if (!running)
            sink.done();
          return running;
        },
        [this](bool) {
          --streams_;
        });
  });
}

}  // namespace molecube
