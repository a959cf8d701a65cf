#include "tools/monitor/app/web_page.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/config_error.h"
#include "idl/topics.h"
#include "tools/config/config_node.h"
#include "tools/config/limits_reader.h"
#include "tools/keystore/enclave_check.h"
#include "tools/keystore/roles.h"
#include "tools/monitor/hmi/http_address.h"

#ifndef NEURODMC_DYGRAPHS_DIR
#define NEURODMC_DYGRAPHS_DIR ""
#endif

namespace neurodmc::monitor {

namespace {

// The token is a secret: the file is made unreadable to others before it is written.
void WriteHttpInfo(const std::string& path, const hmi::HmiServer& server,
                   const std::string& token) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) throw std::runtime_error("--http-info: cannot write " + path);
    ::chmod(temporary.c_str(), S_IRUSR | S_IWUSR);
    out << nlohmann::json{{"url", server.url()}, {"port", server.port()}, {"token", token}}.dump()
        << "\n";
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("--http-info: cannot write " + path);
  }
}

// The scenario's limits: the controller's, read from the same file (none without a
// `limits:` section).
hmi::SignalLimits ScenarioLimits(const std::string& scenario) {
  const config::ConfigNode root = config::ConfigNode::LoadFile(scenario);
  if (!root.Has("limits")) return {};
  const controller::MoveLimits limits =
      config::ReadLimits(root["limits"], config::LoadPlantFile(root["plant"].AsPath()));
  return {limits.y_min, limits.y_max, limits.u_min, limits.u_max};
}

bool Publishes(const keystore::Role& role, const char* topic) {
  return std::find(role.publish.begin(), role.publish.end(), topic) != role.publish.end();
}

}  // namespace

void CheckWebPageOptions(const MonitorCommandLine& options) {
  if (options.http.empty()) return;
  try {
    hmi::ParseHttpAddress(options.http);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError("command line", "", e.what());
  }
  const std::string& enclave = options.transport.security;
  if (options.http_read_only || enclave.empty()) return;
  const std::string role = keystore::InspectEnclave(enclave).role;
  const std::optional<keystore::Role> grants = keystore::FindRole(role);
  if (grants && Publishes(*grants, dds::kSetPointTopic) &&
      Publishes(*grants, dds::kOperatorCommandTopic)) {
    return;
  }
  throw config::ConfigError(
      "command line", "",
      "--http: the page sends set points and commands, which the identity in " + enclave +
          " (role " + role +
          ") may not publish: give the monitor an operator's identity "
          "(neurodmc-keystore add KEYS NAME --role operator), or serve --http-read-only");
}

std::unique_ptr<hmi::HmiServer> StartWebPage(const MonitorCommandLine& options,
                                             const LiveSetup& setup, const Monitor& hub,
                                             hmi::LiveFeed& feed, hmi::OperatorPort* operators) {
  if (options.http.empty()) return nullptr;
  const hmi::HttpAddress address = hmi::ParseHttpAddress(options.http);
  hmi::HmiSettings settings;
  settings.host = address.host;
  settings.port = address.port;
  settings.token = hmi::MakeOperatorToken();
  settings.db = setup.db;
  settings.dmc_alone_summary = options.dmc_alone_summary;
  settings.dygraphs_dir = NEURODMC_DYGRAPHS_DIR;
  settings.limits = ScenarioLimits(options.common.config);
  auto server = std::make_unique<hmi::HmiServer>(settings, hub, feed, setup.meta, operators);
  server->Start();
  if (operators == nullptr) {
    spdlog::info("web page: {} (read-only)", server->url());
  } else {
    spdlog::info("web page: {}  operator token: {}", server->url(), settings.token);
    std::cout << "web page: " << server->url() << "  operator token: " << settings.token
              << std::endl;
  }
  if (!options.http_info.empty()) WriteHttpInfo(options.http_info, *server, settings.token);
  return server;
}

}  // namespace neurodmc::monitor
