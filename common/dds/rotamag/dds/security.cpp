// DDS-Security file properties and authentication log of a rotamag participant (docs/security.md).
#include "rotamag/dds/security.h"

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace rotamag::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

const std::string* findProperty(const fdds::DomainParticipantQos& qos, const std::string& name) {
  for (const auto& p : qos.properties().properties())
    if (p.name() == name) return &p.value();
  return nullptr;
}

const char* envOrNull(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

// A remote participant either authenticates, or is rejected: by this side (its certificate, its permissions:
// onParticipantAuthentication UNAUTHORIZED) or by the peer (this side began the handshake - the lesser GUID does -
// and the peer refused this lab's certificate: no reply ever comes, Fast DDS reports nothing). The second case is
// seen here as a participant discovered but not authenticated within kAuthenticationDeadline.
constexpr auto kAuthenticationDeadline = std::chrono::seconds(5);

class SecurityListener : public fdds::DomainParticipantListener {
 public:
  SecurityListener(std::string service, std::function<void()> rejected)
      : service_(std::move(service)), rejected_(std::move(rejected)), sweeper_([this] { sweep(); }) {}

  ~SecurityListener() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    sweeper_.join();
  }

  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info)
      override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string guid = text(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::DISCOVERED_PARTICIPANT) {
      if (settled_.count(guid) == 0) pending_.emplace(guid, std::chrono::steady_clock::now());
    } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      pending_.erase(guid);
      settled_.erase(guid);
    }
  }

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    const std::string guid = text(info.guid.guidPrefix);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.erase(guid);
      settled_.insert(guid);
    }
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      spdlog::info("[{}] DDS-Security: participant {} authenticated", service_, guid);
      return;
    }
    // Fast DDS logs the reason (handshake, permissions signature) at error level when it has one.
    spdlog::warn("[{}] DDS-Security: participant {} REJECTED (failed authentication or permissions validation): "
                 "nothing it writes is accepted", service_, guid);
    if (rejected_) rejected_();
  }

 private:
  static std::string text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
    std::ostringstream out;
    out << prefix;
    return out.str();
  }

  void sweep() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, std::chrono::milliseconds(500));
      const auto now = std::chrono::steady_clock::now();
      for (auto it = pending_.begin(); it != pending_.end();) {
        if (now - it->second < kAuthenticationDeadline) {
          ++it;
          continue;
        }
        const std::string guid = it->first;
        settled_.insert(guid);
        it = pending_.erase(it);
        lock.unlock();
        spdlog::warn("[{}] DDS-Security: participant {} REJECTED (not authenticated within {} s: its certificate or "
                     "this lab's was refused in the handshake): nothing it writes is accepted", service_, guid,
                     kAuthenticationDeadline.count());
        if (rejected_) rejected_();
        lock.lock();
        it = pending_.begin();  // the map may have changed meanwhile
      }
    }
  }

  std::string service_;
  std::function<void()> rejected_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::map<std::string, std::chrono::steady_clock::time_point> pending_;  // discovered, not yet authenticated
  std::set<std::string> settled_;                                         // authenticated or reported
  std::thread sweeper_;  // last: starts after the members it uses
};

}  // namespace

bool securityEnabled(const fdds::DomainParticipantQos& qos) {
  return findProperty(qos, "dds.sec.auth.plugin") != nullptr;
}

std::string securityIdentity(const std::string& service_name) {
  if (const char* v = envOrNull("ROTAMAG_SECURITY_IDENTITY")) return v;
  return service_name;
}

void addSecurityFiles(fdds::DomainParticipantQos& qos, const std::string& identity) {
  const char* dir_env = envOrNull("ROTAMAG_SECURITY_DIR");
  if (dir_env == nullptr) {
    throw std::runtime_error("the DDS participant profile turns on DDS-Security but ROTAMAG_SECURITY_DIR is not set "
                             "(the folder deploy/security/make_lab_ca.sh made; docs/security.md)");
  }
  const std::string dir(dir_env);
  const std::string id = dir + "/identities/" + identity;
  const std::pair<const char*, std::string> files[] = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", dir + "/ca/identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", id + "/cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", id + "/key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", dir + "/ca/permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", dir + "/governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", id + "/permissions.p7s"},
  };
  std::vector<std::pair<const char*, std::string>> add;  // all checked before any is added: an error changes nothing
  for (const auto& [property, path] : files) {
    if (findProperty(qos, property) != nullptr) continue;  // the profile names its own file
    if (!std::ifstream(path).good()) {
      throw std::runtime_error("DDS-Security identity '" + identity + "': " + path + " cannot be read (" + property +
                               "); enrol it: deploy/security/make_lab_ca.sh enrol <CA dir> " + identity +
                               " <role>, or set ROTAMAG_SECURITY_IDENTITY to an enrolled name");
    }
    add.emplace_back(property, "file://" + path);
  }
  for (const auto& [property, uri] : add) qos.properties().properties().emplace_back(property, uri);
}

std::unique_ptr<fdds::DomainParticipantListener> makeSecurityListener(const std::string& service_name,
                                                                      std::function<void()> rejected) {
  return std::make_unique<SecurityListener>(service_name, std::move(rejected));
}

}  // namespace rotamag::dds
