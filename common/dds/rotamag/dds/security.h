#pragma once
// DDS-Security for a rotamag participant (docs/security.md): a participant profile that names the builtin plugins
// (rotamag.participant.secure) gets the paths of this service's certificate, key and signed documents from
// ROTAMAG_SECURITY_DIR, for the identity ROTAMAG_SECURITY_IDENTITY (default: the service's name), as made by
// deploy/security/make_lab_ca.sh. A rejected remote participant is logged and counted on the service's health.
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace rotamag::dds {

// True when the participant QoS turns on authentication (dds.sec.auth.plugin set, as the secure profile does).
bool securityEnabled(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// The identity a service enrols under: ROTAMAG_SECURITY_IDENTITY if set, else the service's name.
std::string securityIdentity(const std::string& service_name);

// Adds the file properties of `identity` (identity CA, certificate, private key, permissions CA, governance,
// permissions) unless the profile already gives them. Throws std::runtime_error naming the variable or the missing
// file (and how to enrol) when the files are not there.
void addSecurityFiles(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& identity);

// Participant listener of a secure participant: logs every remote participant's authentication outcome and calls
// `rejected` for one that failed authentication or permissions validation.
std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> makeSecurityListener(
    const std::string& service_name, std::function<void()> rejected);

}  // namespace rotamag::dds
