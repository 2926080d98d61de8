// rotamag topics: discovery records grouped by topic and host (topic_list.h).
#include "topic_list.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "dds_introspect.h"
#include "rotamag/dds/node.h"

namespace rotamag::cli {

int runTopics(const TopicsOptions& o) {
  rotamag::dds::shutdown::install();
  Introspection dds;
  rotamag::dds::shutdown::waitFor(std::chrono::milliseconds(static_cast<int64_t>(o.wait_s * 1000)));
  const auto participants = dds.participants();
  const auto endpoints = dds.endpoints();

  auto hostOf = [&](const std::string& prefix) {
    auto it = participants.find(prefix);
    return it == participants.end() ? std::string("(unknown host)") : it->second.host;
  };
  struct Counts { int writers = 0, readers = 0; };
  struct TopicRow {
    std::set<std::string> types;
    std::map<std::string, Counts> hosts;
    Counts total;
  };
  std::map<std::string, TopicRow> topics;
  for (const auto& e : endpoints) {
    TopicRow& row = topics[e.topic];
    row.types.insert(e.type);
    Counts& c = row.hosts[hostOf(e.participant)];
    (e.writer ? c.writers : c.readers)++;
    (e.writer ? row.total.writers : row.total.readers)++;
  }

  if (o.json) {
    nlohmann::ordered_json j;
    j["domain"] = dds.domain();
    j["participants"] = nlohmann::ordered_json::array();
    for (const auto& [prefix, p] : participants) {
      j["participants"].push_back({{"guid_prefix", prefix}, {"name", p.name}, {"host", p.host}, {"addresses", p.addresses}});
    }
    j["topics"] = nlohmann::ordered_json::array();
    for (const auto& [name, row] : topics) {
      nlohmann::ordered_json t;
      t["name"] = name;
      t["types"] = row.types;
      t["writers"] = row.total.writers;
      t["readers"] = row.total.readers;
      t["hosts"] = nlohmann::ordered_json::object();
      for (const auto& [host, c] : row.hosts) t["hosts"][host] = {{"writers", c.writers}, {"readers", c.readers}};
      j["topics"].push_back(t);
    }
    std::cout << j.dump(2) << std::endl;
    return 0;
  }

  std::map<std::string, std::vector<const ParticipantRecord*>> by_host;
  for (const auto& [prefix, p] : participants) by_host[p.host].push_back(&p);
  std::printf("domain %d: %zu participant(s) on %zu host(s)\n", dds.domain(), participants.size(), by_host.size());
  for (const auto& [host, list] : by_host) {
    std::printf("  %s\n", host.c_str());
    for (const auto* p : list) {
      std::string addr;
      for (const auto& a : p->addresses) addr += (addr.empty() ? "" : " ") + a;
      std::printf("    %-28s %s  [%s]\n", p->name.c_str(), p->guid_prefix.c_str(), addr.c_str());
    }
  }
  std::printf("%zu topic(s)\n", topics.size());
  for (const auto& [name, row] : topics) {
    std::string types;
    for (const auto& t : row.types) types += (types.empty() ? "" : ", ") + t;
    std::printf("  %-36s %-36s %d writer(s) %d reader(s)\n", name.c_str(), types.c_str(), row.total.writers,
                row.total.readers);
    for (const auto& [host, c] : row.hosts) {
      std::printf("      %-20s %d writer(s) %d reader(s)\n", host.c_str(), c.writers, c.readers);
    }
  }
  return 0;
}

}  // namespace rotamag::cli
