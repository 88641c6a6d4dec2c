// The addresses a dashboard is announced at: links a user can click (this
// machine's name and addresses for a wildcard bind, never a placeholder),
// with the token kept out of the log, which others may read (a cluster's
// job output, a shared terminal recording).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace molecube {

class DashboardServer;

// The hosts a browser can reach a server bound to `host` by: `host` itself;
// for a wildcard (0.0.0.0, ::) this machine's name, then the address of
// each interface that is up (IPv4; IPv6 too for ::), loopback last.
std::vector<std::string> ReachableHosts(const std::string& host);

// Writes the dashboard's URLs, with their token, to `url_file`, readable by
// this user only (mode 0600), and logs them without the token, saying where
// it is.
void AnnounceDashboard(const DashboardServer& server, const std::filesystem::path& url_file);

}  // namespace molecube
