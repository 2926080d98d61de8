// Introspection: discovery records and topic types from TypeObject / TypeLookup (dds_introspect.h).
#include "dds_introspect.h"

#include <cstdio>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastrtps/utils/IPLocator.h>

#include "rotamag/dds/node.h"
#include "rotamag/dds/security.h"

namespace rotamag::cli {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace t = eprosima::fastrtps::types;
using eprosima::fastrtps::types::ReturnCode_t;

std::string prefixText(const rtps::GuidPrefix_t& prefix) {
  std::string s;
  char b[4];
  for (size_t i = 0; i < rtps::GuidPrefix_t::size; ++i) {
    std::snprintf(b, sizeof b, i == 0 ? "%02x" : ".%02x", prefix.value[i]);
    s += b;
  }
  return s;
}

std::string guidText(const rtps::GUID_t& guid) {
  char b[16];
  std::snprintf(b, sizeof b, "|%02x.%02x.%02x.%02x", guid.entityId.value[0], guid.entityId.value[1],
                guid.entityId.value[2], guid.entityId.value[3]);
  return prefixText(guid.guidPrefix) + b;
}

// Fast DDS 2.9 builds a DynamicType from every complete TypeObject it discovers, for any participant with a
// listener (PDP::check_and_notify_type_discovery), whether anyone wants it or not. For a sequence whose element
// is a struct this process has never registered, TypeObjectFactory names the element "UNDEF", looks that name up,
// gets nullptr and dereferences it (eProsima/Fast-DDS #3296): the monitor would crash on the first Health or
// PositionGoal writer. Giving "UNDEF" an identifier (octet) lets that unwanted DynamicType be built, wrongly and
// harmlessly: nothing here uses it; samples are decoded from the TypeObject itself (rotamag/dds/cdr_decode.h).
// Services avoid the crash by registering every rotamag TypeObject (rotamag/dds/node.cpp); the monitor must not,
// so that it learns types on the wire and shows types it was not built with.
void defuseUndefinedElementCrash() {
  auto* factory = t::TypeObjectFactory::get_instance();
  if (factory->get_type_identifier("UNDEF") != nullptr) return;
  t::TypeIdentifier octet;
  octet._d(t::TK_BYTE);
  factory->add_type_identifier("UNDEF", &octet);
  // The unwanted DynamicType's build then logs errors about the kinds it cannot make sense of: not ours to show.
  eprosima::fastdds::dds::Log::SetCategoryFilter(std::regex("^(?!DYN_TYPES$).*"));
}

Introspection::Introspection() {
  defuseUndefinedElementCrash();
  domain_ = rotamag::dds::domainFromEnvironment();
  const std::string file = rotamag::dds::profilesFile();
  const std::string profile = rotamag::dds::participantProfile();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file '" + file + "' failed to load (set ROTAMAG_DDS_PROFILES)");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS participant profile '" + profile + "' not found in '" + file + "'");
  }
  qos.name("rotamag-cli-monitor");
  // Under the secure profile the monitor is an enrolled identity too (docs/security.md; role observer: reads all).
  if (rotamag::dds::securityEnabled(qos)) {
    rotamag::dds::addSecurityFiles(qos, rotamag::dds::securityIdentity("rotamag-cli-monitor"));
  }
  // A TypeLookup client: asks the writers' participants (servers, rotamag/dds/node.cpp) for nested types.
  qos.wire_protocol().builtin.typelookup_config.use_client = true;
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_), qos, this, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create the monitoring DDS participant on domain " + std::to_string(domain_));
  }
}

Introspection::~Introspection() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::map<std::string, ParticipantRecord> Introspection::participants() const {
  std::lock_guard<std::mutex> l(mutex_);
  return participants_;
}

std::vector<EndpointRecord> Introspection::endpoints() const {
  std::lock_guard<std::mutex> l(mutex_);
  std::vector<EndpointRecord> out;
  for (const auto& [guid, e] : endpoints_) out.push_back(e);
  return out;
}

rotamag::dds::TypeLibrary Introspection::library() const {
  std::lock_guard<std::mutex> l(mutex_);
  return library_;
}

void Introspection::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  const auto& d = info.info;
  const std::string prefix = prefixText(d.m_guid.guidPrefix);
  std::lock_guard<std::mutex> l(mutex_);
  if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
      info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    participants_.erase(prefix);
    for (auto it = endpoints_.begin(); it != endpoints_.end();) {
      if (it->second.participant == prefix) {
        writer_types_.erase(it->first);
        it = endpoints_.erase(it);
      } else {
        ++it;
      }
    }
  } else {
    ParticipantRecord r;
    r.guid_prefix = prefix;
    r.name = d.m_participantName.to_string();
    char host[32];
    std::snprintf(host, sizeof host, "host %02x%02x", d.m_guid.guidPrefix.value[2], d.m_guid.guidPrefix.value[3]);
    r.host = host;
    for (auto p : d.m_properties) {
      if (p.first() == "fastdds.physical_data.host" && !p.second().empty()) r.host = p.second();
    }
    std::set<std::string> addresses;
    std::vector<rtps::Locator_t> locators(d.default_locators.unicast.begin(), d.default_locators.unicast.end());
    locators.insert(locators.end(), d.metatraffic_locators.unicast.begin(), d.metatraffic_locators.unicast.end());
    for (const auto& loc : locators) {
      if (loc.kind == LOCATOR_KIND_UDPv4) addresses.insert(rtps::IPLocator::toIPv4string(loc));
      else if (loc.kind == LOCATOR_KIND_UDPv6) addresses.insert(rtps::IPLocator::toIPv6string(loc));
      else if (loc.kind == LOCATOR_KIND_SHM) addresses.insert("shm");
    }
    r.addresses.assign(addresses.begin(), addresses.end());
    participants_[prefix] = r;
  }
  changed_.notify_all();
}

namespace {
// What writer and reader discovery data have in common (WriterProxyData / ReaderProxyData).
template <class ProxyData>
EndpointRecord endpointRecord(const ProxyData& d, const std::string& guid, bool writer) {
  EndpointRecord r;
  r.guid = guid;
  r.participant = prefixText(d.guid().guidPrefix);
  r.topic = d.topicName().to_string();
  r.type = d.typeName().to_string();
  r.writer = writer;
  r.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  r.transient_local = d.m_qos.m_durability.kind >= fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  r.exclusive = d.m_qos.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
  return r;
}
}  // namespace

void Introspection::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  const auto& d = info.info;
  const std::string guid = guidText(d.guid());
  std::lock_guard<std::mutex> l(mutex_);
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    endpoints_.erase(guid);
    writer_types_.erase(guid);
  } else {
    EndpointRecord r = endpointRecord(d, guid, true);
    // Preferred: the complete TypeObject in the writer's discovery data (auto_fill_type_object).
    if (d.has_type() && d.has_type_id() && library_.add(d.type_id().m_type_identifier, d.type().m_type_object)) {
      r.has_type_object = true;
      writer_types_[guid] = {d.type_id().m_type_identifier, r.type};
    } else if (d.has_type_information() && d.type_information().assigned()) {
      // XTypes 1.2 TypeInformation only: the top-level type comes from TypeLookup too.
      const t::TypeIdentifier& id = d.type_information().type_information.complete().typeid_with_size().type_id();
      if (id._d() == t::EK_COMPLETE) writer_types_[guid] = {id, r.type};
    }
    endpoints_[guid] = r;
  }
  changed_.notify_all();
}

void Introspection::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  const auto& d = info.info;
  const std::string guid = guidText(d.guid());
  std::lock_guard<std::mutex> l(mutex_);
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    endpoints_.erase(guid);
  } else {
    EndpointRecord r = endpointRecord(d, guid, false);
    r.has_type_object = d.has_type();
    endpoints_[guid] = r;
  }
  changed_.notify_all();
}

void Introspection::on_type_discovery(fdds::DomainParticipant*, const rtps::SampleIdentity&,
                                      const eprosima::fastrtps::string_255&, const t::TypeIdentifier* identifier,
                                      const t::TypeObject* object, t::DynamicType_ptr) {
  if (identifier == nullptr || object == nullptr) return;
  std::lock_guard<std::mutex> l(mutex_);
  library_.add(*identifier, *object);  // a TypeLookup getTypes reply (complete TypeObjects only)
  changed_.notify_all();
}

std::optional<Introspection::TopicType> Introspection::waitForTopicType(const std::string& topic,
                                                                        std::chrono::steady_clock::time_point deadline,
                                                                        std::string* why) {
  std::optional<std::chrono::steady_clock::time_point> last_request;  // none yet (min() would overflow below)
  std::set<std::string> requested;                                    // TypeLibrary::hashKey of ids asked for
  std::string reason = "no writer of '" + topic + "' discovered";
  std::unique_lock<std::mutex> l(mutex_);
  while (true) {
    std::optional<TopicType> found;
    std::vector<t::TypeIdentifier> missing;
    bool any_writer = false;
    bool all_reliable = true, all_transient = true, all_exclusive = true;
    for (const auto& [guid, e] : endpoints_) {
      if (!e.writer || e.topic != topic) continue;
      any_writer = true;
      all_reliable = all_reliable && e.reliable;
      all_transient = all_transient && e.transient_local;
      all_exclusive = all_exclusive && e.exclusive;
      auto wt = writer_types_.find(guid);
      if (wt == writer_types_.end()) continue;
      auto m = library_.missing(wt->second.id);
      if (m.empty() && !found) found = TopicType{wt->second.type_name, wt->second.id};
      if (!m.empty() && missing.empty()) missing = m;
    }
    if (found) {
      found->reliable = all_reliable;
      found->transient_local = all_transient;
      found->exclusive = all_exclusive;
      return found;
    }
    if (any_writer) {
      reason = missing.empty() ? "the writers of '" + topic + "' announce no TypeObject nor TypeInformation"
                               : "TypeLookup did not answer for " + std::to_string(missing.size()) +
                                     " nested type(s) of '" + topic + "' (are the writers' participants TypeLookup servers?)";
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || rotamag::dds::shutdown::requested()) break;
    // Ask at once for identifiers not asked for yet (the next nesting level after a reply), and again for all
    // of them every second (a request sent before the TypeLookup endpoints matched is lost).
    bool fresh = false;
    for (const auto& id : missing) fresh = requested.insert(rotamag::dds::TypeLibrary::hashKey(id)).second || fresh;
    if (!missing.empty() && (fresh || !last_request || now - *last_request > std::chrono::seconds(1))) {
      last_request = now;
      l.unlock();  // the reply comes on a Fast DDS thread that takes mutex_
      t::TypeIdentifierSeq ids(missing.begin(), missing.end());
      participant_->get_types(ids);
      l.lock();
      continue;
    }
    changed_.wait_until(l, std::min(deadline, now + std::chrono::milliseconds(200)));
  }
  if (why != nullptr) *why = reason;
  return std::nullopt;
}

}  // namespace rotamag::cli
