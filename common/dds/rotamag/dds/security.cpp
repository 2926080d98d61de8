// DDS-Security file properties and authentication log of a rotamag participant (docs/security.md).
#include "rotamag/dds/security.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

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

class SecurityListener : public fdds::DomainParticipantListener {
 public:
  SecurityListener(std::string service, std::function<void()> rejected)
      : service_(std::move(service)), rejected_(std::move(rejected)) {}

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid;
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      spdlog::info("[{}] DDS-Security: participant {} authenticated", service_, guid.str());
      return;
    }
    // Fast DDS logs the reason (certificate chain, handshake, permissions signature) just before this line.
    spdlog::warn("[{}] DDS-Security: participant {} REJECTED (failed authentication or permissions validation): "
                 "nothing it writes is accepted", service_, guid.str());
    if (rejected_) rejected_();
  }

 private:
  std::string service_;
  std::function<void()> rejected_;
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
  for (const auto& [property, path] : files) {
    if (findProperty(qos, property) != nullptr) continue;  // the profile names its own file
    if (!std::ifstream(path).good()) {
      throw std::runtime_error("DDS-Security identity '" + identity + "': " + path + " cannot be read (" + property +
                               "); enrol it: deploy/security/make_lab_ca.sh enrol <CA dir> " + identity +
                               " <role>, or set ROTAMAG_SECURITY_IDENTITY to an enrolled name");
    }
    qos.properties().properties().emplace_back(property, "file://" + path);
  }
}

std::unique_ptr<fdds::DomainParticipantListener> makeSecurityListener(const std::string& service_name,
                                                                      std::function<void()> rejected) {
  return std::make_unique<SecurityListener>(service_name, std::move(rejected));
}

}  // namespace rotamag::dds
