#pragma once
// Discovery for the monitoring commands (`rotamag topics`, `echo`, `hz`): one participant on the project's
// profile that acts as a TypeLookup client, records every remote participant, writer and reader it discovers
// (builtin discovery, DomainParticipantListener), and learns topic types on the wire only: a writer's
// discovery data carries its type's complete TypeObject; the nested types are fetched from the writer's
// participant with TypeLookup getTypes (docs/dds.md "Type lookup"). Nothing here knows rotamag's IDL.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "rotamag/dds/type_library.h"

namespace rotamag::cli {

// A host as Fast DDS tells it: bytes 2-3 of the GUID prefix are the host id (the same on one machine), and
// the participant's unicast addresses say where it is reachable.
struct ParticipantRecord {
  std::string guid_prefix;
  std::string name;
  std::string host;                    // "host <id hex>"
  std::vector<std::string> addresses;  // its unicast locators, user and discovery traffic (UDP addresses; SHM as "shm")
};

struct EndpointRecord {
  std::string guid;
  std::string participant;             // GUID prefix of its participant
  std::string topic;
  std::string type;
  bool writer = false;
  bool reliable = false;
  bool transient_local = false;
  bool exclusive = false;              // exclusive ownership (rotamag/dds/topic_ownership.h)
  bool has_type_object = false;        // its discovery data carried a complete TypeObject
};

class Introspection : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // Joins the domain of ROTAMAG_DOMAIN_ID with the profile rotamag::dds::participantProfile() names.
  Introspection();
  ~Introspection() override;
  Introspection(const Introspection&) = delete;
  Introspection& operator=(const Introspection&) = delete;

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  int domain() const { return domain_; }

  std::map<std::string, ParticipantRecord> participants() const;
  std::vector<EndpointRecord> endpoints() const;

  // Waits (until `deadline`) for a writer of `topic` and for its type to be known completely, asking the
  // TypeLookup service for what is missing. Returns the type's name and identifier; std::nullopt on timeout,
  // with `why` saying what was missing (no writer, type object not sent, nested types unanswered).
  struct TopicType {
    std::string type_name;
    eprosima::fastrtps::types::TypeIdentifier id;
    bool reliable = false;         // every writer discovered so far is reliable
    bool transient_local = false;  // ... and transient-local
    bool exclusive = false;        // every writer has exclusive ownership: a reader must ask for it to match
  };
  std::optional<TopicType> waitForTopicType(const std::string& topic, std::chrono::steady_clock::time_point deadline,
                                            std::string* why);

  // A copy of the types learnt so far (discovery keeps adding to the original from its own threads).
  rotamag::dds::TypeLibrary library() const;

  // DomainParticipantListener
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_type_discovery(eprosima::fastdds::dds::DomainParticipant*, const eprosima::fastrtps::rtps::SampleIdentity&,
                         const eprosima::fastrtps::string_255&, const eprosima::fastrtps::types::TypeIdentifier* identifier,
                         const eprosima::fastrtps::types::TypeObject* object,
                         eprosima::fastrtps::types::DynamicType_ptr) override;

 private:
  struct WriterType {
    eprosima::fastrtps::types::TypeIdentifier id;  // complete identifier of the topic type (from discovery)
    std::string type_name;
  };

  int domain_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, ParticipantRecord> participants_;
  std::map<std::string, EndpointRecord> endpoints_;        // by endpoint GUID
  std::map<std::string, WriterType> writer_types_;         // by writer GUID, writers that sent a type identifier
  rotamag::dds::TypeLibrary library_;
};

// Before any participant that must not register rotamag's TypeObjects (this monitor, `rotamag replay`): keeps
// Fast DDS 2.9 from crashing on remote types with sequences of structs (eProsima/Fast-DDS #3296; the .cpp says how).
void defuseUndefinedElementCrash();

std::string guidText(const eprosima::fastrtps::rtps::GUID_t& guid);
std::string prefixText(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

}  // namespace rotamag::cli
