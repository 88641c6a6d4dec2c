#include "master/dashboard/dashboard_urls.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include "master/dashboard/dashboard_server.h"

namespace molecube {

std::vector<std::string> ReachableHosts(const std::string& host) {
  const bool any4 = host == "0.0.0.0";
  const bool any6 = host == "::";
  if (!any4 && !any6)
    return {host};
  std::vector<std::string> hosts;
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) == 0 && name[0] != '\0')
    hosts.emplace_back(name);
  std::vector<std::string> loopback;
  ifaddrs* interfaces = nullptr;
  if (getifaddrs(&interfaces) == 0) {
    for (const ifaddrs* i = interfaces; i; i = i->ifa_next) {
      if (!i->ifa_addr || !(i->ifa_flags & IFF_UP))
        continue;
      char text[INET6_ADDRSTRLEN] = {};
      const int family = i->ifa_addr->sa_family;
      if (family == AF_INET) {
        inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text,
                  sizeof text);
      } else if (family == AF_INET6 && any6) {
        const in6_addr& a = reinterpret_cast<const sockaddr_in6*>(i->ifa_addr)->sin6_addr;
        if (IN6_IS_ADDR_LINKLOCAL(&a))  // needs a %interface a browser will not take
          continue;
        inet_ntop(AF_INET6, &a, text, sizeof text);
      } else {
        continue;
      }
      std::vector<std::string>& into = (i->ifa_flags & IFF_LOOPBACK) ? loopback : hosts;
      if (std::find(into.begin(), into.end(), text) == into.end())
        into.emplace_back(text);
    }
    freeifaddrs(interfaces);
  }
  hosts.insert(hosts.end(), loopback.begin(), loopback.end());
  if (hosts.empty())
    hosts.emplace_back(any4 ? "127.0.0.1" : "::1");
  return hosts;
}

void AnnounceDashboard(const DashboardServer& server, const std::filesystem::path& url_file) {
  const std::vector<std::string> urls = server.urls(/*with_token=*/true);
  const int fd = open(url_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd >= 0) {
    fchmod(fd, 0600);  // a file left by an earlier run keeps no wider mode
    const std::string text = fmt::format("{}\n", fmt::join(urls, "\n"));
    const bool written = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    close(fd);
    if (!written)
      spdlog::warn("could not write {}", url_file.string());
  } else {
    spdlog::warn("could not write {}", url_file.string());
  }
  const std::vector<std::string> shown = server.urls(/*with_token=*/false);
  if (server.has_token()) {
    spdlog::info("dashboard: {} (the links with their token are in {}, readable by you only)",
                 fmt::join(shown, " "), url_file.string());
  } else {
    spdlog::info("dashboard: {}", fmt::join(shown, " "));
  }
}

}  // namespace molecube
