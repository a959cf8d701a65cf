#pragma once

#include <memory>

#include "tools/monitor/app/monitor_options.h"
#include "tools/monitor/hmi/hmi_server.h"
#include "tools/monitor/live_setup.h"

namespace neurodmc::monitor {

/// Refuses, before DDS is asked, a bad --http address, and a secured monitor whose page would
/// write (--http without --http-read-only) under an identity whose role may not publish set
/// points and commands.
/// @throws config::ConfigError naming the address, or the role and the two ways out.
void CheckWebPageOptions(const MonitorCommandLine& options);

/// Starts the web page of --http: a fresh operator token, the server bound, its URL and token
/// printed (and written to --http-info, mode 0600, once it serves). Returns null without
/// --http.
/// @param operators null for --http-read-only.
/// @throws std::runtime_error when it cannot listen.
std::unique_ptr<hmi::HmiServer> StartWebPage(const MonitorCommandLine& options,
                                             const LiveSetup& setup, const Monitor& hub,
                                             hmi::LiveFeed& feed, hmi::OperatorPort* operators);

}  // namespace neurodmc::monitor
