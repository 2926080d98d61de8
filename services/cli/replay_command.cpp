// rotamag replay (replay_command.h).
#include "replay_command.h"

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds_introspect.h"
#include "raw_sample_type.h"
#include "record_types.h"
#include "replay_rules.h"
#include "replay_types.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/topic_ownership.h"
#include "rotamag/dds/topic_timing.h"
#include "rotamag/msg/all_type_objects.h"
#include "rotamag/record/mcap_reader.h"

namespace rotamag::cli {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

eprosima::fastrtps::Duration_t durationOf(std::chrono::nanoseconds d) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(d.count() / 1'000'000'000),
                          static_cast<uint32_t>(d.count() % 1'000'000'000));
}

struct ReplayChannel {
  std::string topic;
  RecordedType type;
  size_t max_size = 0;
  uint64_t count = 0;
  fdds::Topic* dds_topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  AnnouncedType announced = AnnouncedType::kRecorded;
};

// One participant on the replay domain with the project's profile; deletes everything it made.
class ReplayParticipant {
 public:
  explicit ReplayParticipant(int domain) {
    // The compiled TypeObjects, as in every service (rotamag/dds/node.cpp): replayed rotamag types are announced
    // from them (replay_types.h), and Fast DDS 2.9 does not crash on readers whose types have sequences of structs
    // (eProsima/Fast-DDS #3296); the defuse is for such types that are not rotamag's.
    rotamag::msg::registerAllTypeObjects();
    defuseUndefinedElementCrash();
    const std::string file = rotamag::dds::profilesFile();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("DDS profiles file '" + file + "' failed to load (set ROTAMAG_DDS_PROFILES)");
    }
    fdds::DomainParticipantQos qos;
    const std::string profile = rotamag::dds::participantProfile();
    if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("DDS participant profile '" + profile + "' not found in '" + file + "'");
    }
    qos.name("rotamag-replay");
    // TypeLookup server, as every service: `rotamag echo` asks it for the types nested in a replayed topic's type.
    qos.wire_protocol().builtin.typelookup_config.use_server = true;
    participant_ = factory->create_participant(domain, qos);
    if (participant_ == nullptr) throw std::runtime_error("cannot join DDS domain " + std::to_string(domain));
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher_ == nullptr) throw std::runtime_error("cannot create a publisher");
  }
  ~ReplayParticipant() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  void open(ReplayChannel& c) {
    auto* raw = new RawSampleType(c.type.type_name, static_cast<uint32_t>(c.max_size + 64));
    fdds::TypeSupport ts(raw);  // owns it
    c.announced = announceRecordedType(c.type, *raw);
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type '" + c.type.type_name + "' for '" + c.topic + "'");
    }
    c.dds_topic = participant_->create_topic(c.topic, c.type.type_name, fdds::TOPIC_QOS_DEFAULT);
    if (c.dds_topic == nullptr) throw std::runtime_error("cannot create topic '" + c.topic + "'");
    const std::string role = replayRole(c.topic, c.type.reliable, c.type.transient_local);
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile("rotamag." + role + ".writer", qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("DataWriter profile 'rotamag." + role + ".writer' missing from " + rotamag::dds::profilesFile());
    }
    // What every rotamag writer of this topic offers (rotamag/dds/topic_timing.h: readers that request a deadline
    // or a liveliness lease match only writers that offer it).
    const rotamag::dds::TopicTiming timing = rotamag::dds::topicTiming(c.topic);
    if (timing.deadline.count() > 0) qos.deadline().period = durationOf(timing.deadline);
    if (timing.liveliness_lease.count() > 0) {
      qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      qos.liveliness().lease_duration = durationOf(timing.liveliness_lease);
    }
    // Exclusive topics (setpoints: rotamag/dds/topic_ownership.h) match only exclusive writers; strength 0, so a
    // live planner on the same domain outranks the replay.
    if (rotamag::dds::exclusiveOwnership(c.topic)) qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    qos.data_sharing().off();
    c.writer = publisher_->create_datawriter(c.dds_topic, qos, nullptr, fdds::StatusMask::none());
    if (c.writer == nullptr) throw std::runtime_error("cannot create a DataWriter on '" + c.topic + "' (role " + role + ")");
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
};

}  // namespace

namespace {

namespace xt = eprosima::fastrtps::types;

// Member `index` of the (base-less) struct type `id` in the recording's type library, if it is named `name`.
const xt::CompleteStructMember* structMember(const RecordedType& type, const xt::TypeIdentifier& id, size_t index,
                                             const char* name) {
  const xt::CompleteTypeObject* o = type.library.find(id);
  if (o == nullptr || o->_d() != xt::TK_STRUCTURE || o->struct_type().member_seq().size() <= index) return nullptr;
  if (o->struct_type().header().base_type()._d() != xt::TK_NONE) return nullptr;
  const auto& m = o->struct_type().member_seq()[index];
  return m.detail().name() == name ? &m : nullptr;
}

// Member `index` of the sample's leading `header` (rotamag::msg::SampleHeader), if it is `name` of kind `kind`.
bool headerMemberIs(const RecordedType& type, size_t index, const char* name, xt::TypeKind kind) {
  const auto* header = structMember(type, type.id, 0, "header");
  if (header == nullptr) return false;
  const auto* m = structMember(type, header->common().member_type_id(), index, name);
  return m != nullptr && m->common().member_type_id()._d() == kind;
}

}  // namespace

std::optional<int64_t> headerStamp(const RecordedType& type, const std::vector<uint8_t>& payload) {
  if (!headerMemberIs(type, 0, "stamp_ns", xt::TK_INT64) || payload.size() < 12) return std::nullopt;
  // Plain CDR: the int64 is the first datum, at data offset 0 (aligned), after the 4-byte encapsulation header.
  const bool little = payload[1] == 1;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(payload[4 + (little ? i : 7 - i)]) << (8 * i);
  return static_cast<int64_t>(v);
}

bool setHeaderSeq(const RecordedType& type, std::vector<uint8_t>& payload, uint64_t seq) {
  if (!headerMemberIs(type, 0, "stamp_ns", xt::TK_INT64) || !headerMemberIs(type, 1, "seq", xt::TK_UINT64) ||
      payload.size() < 20)
    return false;
  // Plain CDR: int64 stamp_ns at data offset 0, uint64 seq at 8 (aligned), after the 4-byte encapsulation header.
  const bool little = payload[1] == 1;
  for (int i = 0; i < 8; ++i) payload[4 + 8 + (little ? i : 7 - i)] = static_cast<uint8_t>(seq >> (8 * i));
  return true;
}

int runReplay(const ReplayOptions& o) {
  rotamag::dds::shutdown::install();
  if (!(o.rate > 0)) {
    std::cerr << "rotamag replay: --rate must be > 0" << std::endl;
    return 2;
  }
  std::map<uint16_t, ReplayChannel> channels;
  std::set<std::string> skipped;
  int domain = 0;
  try {
    domain = replayDomain(o.domain, rotamag::dds::domainFromEnvironment());
    // Pass 1: the channels and their largest sample (the writers' payload bound).
    rotamag::record::McapReader scan(o.file);
    rotamag::record::McapMessage m;
    std::map<uint16_t, std::pair<size_t, uint64_t>> sizes;
    while (scan.next(m)) {
      auto& s = sizes[m.channel_id];
      s.first = std::max(s.first, m.data.size());
      ++s.second;
    }
    std::set<std::string> recorded;
    for (const auto& [id, c] : scan.channels()) recorded.insert(c.topic);
    const std::set<std::string> named(o.topics.begin(), o.topics.end());
    for (const auto& t : named) {
      if (!recorded.count(t)) throw std::invalid_argument("topic '" + t + "' is not in '" + o.file + "'");
      if (isActuationTopic(t) && !o.include_actuation) {
        throw std::invalid_argument("'" + t + "' is an actuation topic: replaying it needs --include-actuation");
      }
    }
    for (const auto& [id, c] : scan.channels()) {
      const bool chosen = named.empty() ? !isClockTopic(c.topic) && (o.include_actuation || !isActuationTopic(c.topic))
                                        : named.count(c.topic) > 0;
      if (!chosen || sizes.count(id) == 0) {
        if (!chosen) skipped.insert(c.topic);
        continue;
      }
      ReplayChannel rc;
      rc.topic = c.topic;
      rc.type = recordedTypeFrom(c.metadata);
      rc.max_size = sizes[id].first;
      channels[id] = std::move(rc);
    }
  } catch (const std::exception& e) {
    std::cerr << "rotamag replay: " << e.what() << std::endl;
    return 2;
  }
  if (channels.empty()) {
    std::cerr << "rotamag replay: nothing to replay in '" << o.file << "'" << std::endl;
    return 2;
  }

  std::unique_ptr<ReplayParticipant> dds;
  try {
    dds = std::make_unique<ReplayParticipant>(domain);
    for (auto& [id, c] : channels) dds->open(c);
  } catch (const std::exception& e) {
    std::cerr << "rotamag replay: " << e.what() << std::endl;
    return 1;
  }
  std::cerr << "rotamag replay: " << o.file << " -> domain " << domain << ", " << channels.size() << " topics at rate "
            << o.rate << "x" << (skipped.empty() ? "" : "; not replayed:");
  for (const auto& s : skipped) std::cerr << " " << s;
  std::cerr << std::endl;
  for (const auto& [id, c] : channels) {
    std::cerr << "rotamag replay: " << c.topic << " as " << c.type.type_name
              << (c.announced == AnnouncedType::kCompiled ? " (rotamag's compiled TypeObject)"
                                                          : " (the recording's TypeObject: not rotamag's compiled type)")
              << std::endl;
  }
  // Let the services' readers match (discovery announces every 1 s in the project's profiles).
  rotamag::dds::shutdown::waitFor(std::chrono::milliseconds(static_cast<int64_t>(o.match_wait_s * 1000)));

  // Pass 2: publish at the recorded pace.
  rotamag::record::McapReader reader(o.file);
  rotamag::record::McapMessage m;
  bool started = false;
  uint64_t t0 = 0;
  std::chrono::steady_clock::time_point w0;
  uint64_t sent = 0, refused = 0;
  RawSample sample;
  while (!rotamag::dds::shutdown::requested() && reader.next(m)) {
    auto it = channels.find(m.channel_id);
    if (it == channels.end()) continue;
    const bool first = !started;
    if (!started) {
      started = true;
      w0 = std::chrono::steady_clock::now();
    }
    uint64_t when = m.log_time;
    if (o.pace_by_stamp) {
      const auto stamp = headerStamp(it->second.type, m.data);
      if (!stamp) {
        std::cerr << "rotamag replay: --pace stamp: '" << it->second.topic << "' has no header.stamp_ns" << std::endl;
        return 2;
      }
      when = static_cast<uint64_t>(*stamp);
    }
    if (first) t0 = when;
    const auto due = w0 + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(
                              static_cast<int64_t>(when - t0)) / o.rate));
    const auto now = std::chrono::steady_clock::now();
    if (due > now && rotamag::dds::shutdown::waitFor(due - now)) break;
    sample.bytes = std::move(m.data);
    eprosima::fastrtps::Time_t stamp(static_cast<int32_t>(m.publish_time / 1'000'000'000ull),
                                     static_cast<uint32_t>(m.publish_time % 1'000'000'000ull));
    if (isOperatorCommandTopic(it->second.topic)) {
      // A new command on the replay domain (replay_rules.h): stamped now, numbered by this writer.
      eprosima::fastrtps::Time_t::now(stamp);
      setHeaderSeq(it->second.type, sample.bytes, it->second.count + 1);
    }
    if (it->second.writer->write_w_timestamp(&sample, fdds::HANDLE_NIL, stamp) == ReturnCode_t::RETCODE_OK) {
      ++it->second.count;
      ++sent;
    } else {
      ++refused;
    }
  }
  rotamag::dds::shutdown::waitFor(std::chrono::milliseconds(static_cast<int64_t>(o.linger_s * 1000)));
  for (const auto& [id, c] : channels) std::cout << "replayed " << c.topic << ": " << c.count << " messages" << std::endl;
  std::cout << "replayed " << sent << " messages on " << channels.size() << " topics to domain " << domain
            << (refused ? ", " + std::to_string(refused) + " refused by DDS" : std::string()) << std::endl;
  return refused ? 1 : 0;
}

}  // namespace rotamag::cli
