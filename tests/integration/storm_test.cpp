// Issue 12 "Bad input": a storm of invalid and adversarial samples on every command and setpoint topic while the
// closed loop holds a hover (paced, as on a rig: plant, cameras + localization, field planner, coil drive).
//
// The storm node (its own participant, plain DataWriters so it chooses header.seq itself) sends, in bursts at
// 10 kHz:
//   - samples whose content every consumer must reject: NaN, +-inf, huge values, negative rates/speeds/timeouts/
//     magnitudes, zero axes, unknown device ids (also valid-looking commands for a device nobody steers);
//   - valid-looking samples that must be rejected for their sequence number alone (header.seq 0, a duplicate of
//     the writer's last seq, or below it: a stale or replayed sample): a zero velocity, a goal 1 mm away, a stop,
//     a coil command that switches the amplifiers off. Each is sent only after a first sample of that writer
//     with a high seq reached the consumer (rotamag/dds/sequence_guard.h).
// Nothing valid and fresh is ever sent (a valid command would legitimately move the swimmer), except one
// DriveControl enable per storm writer, a no-op on a running drive, which sets that writer's seq high.
//
// Required: every service alive at the end; no coil current above the amplifiers' continuous rating
// (coils.yaml) in any coil-state sample; the swimmer within 50 um of its undisturbed hover; and every rejection
// counted on health: on the reliable command topics exactly (bursts <= half the history depth and acknowledged
// before the next, so every sample reaches its reader), on the setpoint topic (the drive hears only the
// planner, the owner) and the best-effort coil commands as far as they were delivered.
//
// Duration: ROTAMAG_STORM_SECONDS (default 15 in the suite; the run is 60):
//   ROTAMAG_STORM_SECONDS=60 ROTAMAG_DOMAIN_ID=111 build/tests/integration/integration_storm --gtest_filter='Storm.*'
//   (the figures: the lines starting "[storm]")
// Results: docs/reliability.md "Storm".
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/topic_ownership.h"
#include "rotamag/dds/topic_timing.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace rdds = rotamag::dds;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHoverBound = 50e-6;       // [m] issue 12: held within 50 um of the undisturbed hover
constexpr auto kBurstSpacing = 100us;       // 10 kHz inside a burst
constexpr auto kCyclePeriod = 100ms;        // one burst per topic per cycle
constexpr uint64_t kFirstSeq = 1000000;     // each storm writer's first (fresh) seq

double stormSeconds() {
  const char* v = std::getenv("ROTAMAG_STORM_SECONDS");
  if (v == nullptr || *v == '\0') return 15.0;
  const double s = std::atof(v);
  if (!(s > 0 && s <= 3600)) throw std::invalid_argument("ROTAMAG_STORM_SECONDS must be in (0, 3600] s");
  return s;
}

// A plain DataWriter with the rotamag role's QoS (as Node::createWriter makes it: profile, offered deadline,
// exclusive ownership at strength 0 on the setpoint topics), writing header.seq as given.
template <class PubSubT>
class StormWriter {
 public:
  using T = typename PubSubT::type;
  StormWriter(fdds::DomainParticipant* p, fdds::Publisher* pub, const std::string& topic, const std::string& role)
      : participant_(p), publisher_(pub), name_(topic) {
    fdds::TypeSupport type(new PubSubT());
    if (type.register_type(p) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("storm: cannot register the type of " + topic);
    topic_ = p->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) throw std::runtime_error("storm: cannot create topic " + topic);
    fdds::DataWriterQos qos;
    if (pub->get_datawriter_qos_from_profile("rotamag." + role + ".writer", qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("storm: no profile rotamag." + role + ".writer");
    const rdds::TopicTiming timing = rdds::topicTiming(topic);
    if (timing.deadline.count() > 0) {
      const int64_t ns = timing.deadline.count();
      qos.deadline().period = eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000),
                                                             static_cast<uint32_t>(ns % 1000000000));
    }
    if (rdds::exclusiveOwnership(topic)) {  // strength 0, as every writer that is not a planner
      qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
      qos.ownership_strength().value = 0;
    }
    writer_ = pub->create_datawriter(topic_, qos);
    if (writer_ == nullptr) throw std::runtime_error("storm: cannot create a writer on " + topic);
  }
  ~StormWriter() {
    publisher_->delete_datawriter(writer_);
    participant_->delete_topic(topic_);
  }
  StormWriter(const StormWriter&) = delete;
  StormWriter& operator=(const StormWriter&) = delete;

  // Writes `sample` with header.seq = seq exactly; tallies it fresh (seq above every seq sent so far) or stale.
  void write(T& sample, uint64_t seq) {
    sample.header().seq(seq);
    sample.header().stamp_ns(rdds::nowNs());
    const bool fresh = seq != 0 && seq > top_;
    if (writer_->write(&sample, fdds::HANDLE_NIL) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      ++refused_;
      return;
    }
    if (fresh) {
      top_ = seq;
      ++fresh_;
    } else {
      ++stale_;
    }
  }
  uint64_t nextFresh() const { return top_ == 0 ? kFirstSeq : top_ + 1; }
  uint64_t top() const { return top_; }
  // Every sample in every matched reader's history (reliable roles).
  bool acked(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, static_cast<uint32_t>(timeout.count() * 1000000))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }
  const std::string& name() const { return name_; }
  uint64_t fresh() const { return fresh_; }
  uint64_t stale() const { return stale_; }
  uint64_t refused() const { return refused_; }
  uint64_t sent() const { return fresh_ + stale_; }

 private:
  fdds::DomainParticipant* participant_;
  fdds::Publisher* publisher_;
  std::string name_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  uint64_t top_ = 0;
  uint64_t fresh_ = 0, stale_ = 0, refused_ = 0;
};

// A stale seq: 0, the writer's last (a duplicate) or below it (out of order), in turn.
uint64_t staleSeq(uint64_t top, int i) {
  if (top < kFirstSeq) throw std::logic_error("storm: a stale seq before the writer's first sample");
  switch (i % 3) {
    case 0: return 0;
    case 1: return top;
    default: return top - 1 - static_cast<uint64_t>(i % 997);
  }
}

msg::Vector3 vec(double x, double y, double z) { return rdds::toMsg(Vec3(x, y, z)); }

// The newest health counters of `service` (empty if it has published none).
std::map<std::string, uint64_t> countersOf(const BenchStack& s, const std::string& service) {
  std::map<std::string, uint64_t> out;
  const auto h = s.healthOf(service);
  if (h.empty()) return out;
  for (const auto& c : h.back().counters()) out[c.name().to_string()] = c.value();
  return out;
}
uint64_t delta(const std::map<std::string, uint64_t>& after, const std::map<std::string, uint64_t>& before,
               const std::string& name) {
  const auto a = after.find(name), b = before.find(name);
  return (a == after.end() ? 0 : a->second) - (b == before.end() ? 0 : b->second);
}

// The amplifiers' continuous current rating per channel [A] (coils.yaml: one entry or one per channel).
std::vector<double> continuousCurrentLimits() {
  const YAML::Node coils = YAML::LoadFile(sourceDir() + "/deploy/config/coils.yaml");
  const YAML::Node a = coils["amplifiers"];
  std::vector<double> out;
  if (a.IsSequence()) {
    for (const auto& e : a) out.push_back(e["continuous_current"].as<double>());
  } else {
    out.assign(3, a["continuous_current"].as<double>());
  }
  if (out.size() != 3) throw std::runtime_error("coils.yaml: amplifiers: one entry or three");
  return out;
}

class Storm {
 public:
  Storm(rdds::Node& node, const Vec3& hover)
      : node_(node),
        hover_(hover),
        publisher_(node.participant()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)),
        velocity_(node.participant(), publisher_, rdds::topic::kVelocityCommand, "command"),
        goal_(node.participant(), publisher_, rdds::topic::kPositionGoal, "command"),
        control_(node.participant(), publisher_, rdds::topic::kDriveControl, "command"),
        setpoint_(node.participant(), publisher_, rdds::topic::kFieldSetpoint, "setpoint"),
        coil_(node.participant(), publisher_, rdds::topic::kCoilCommand, "stream"),
        magnet_setpoint_(node.participant(), publisher_, rdds::topic::kMagnetSetpoint, "setpoint"),
        magnet_task_(node.participant(), publisher_, rdds::topic::kMagnetTask, "command") {}
  ~Storm() {
    stop();
    // The writers go first (their destructors), then the publisher; the Node deletes what is left.
  }

  // Matched by the consumers (planner: velocity, goal, control; drive: control, setpoint; plant: coil command).
  bool matched(std::chrono::milliseconds timeout) {
    return waitFor([&] { return velocity_.matched() >= 1 && goal_.matched() >= 1 && control_.matched() >= 2 &&
                                setpoint_.matched() >= 1 && coil_.matched() >= 1; },
                   timeout);
  }

  // Each writer's first sample, with a high seq: from here on a lower one is stale at its reader. Reliable ones
  // are acknowledged; the plant's best-effort coil command is re-sent until the plant counts its rejection.
  bool prime(const BenchStack& s, std::chrono::milliseconds timeout) {
    msg::VelocityCommand v;
    v.device_id("ghost");  // valid-looking, for a device nobody steers: rejected
    v.velocity(vec(1e-4, 0, 0));
    velocity_.write(v, velocity_.nextFresh());
    msg::PositionGoal g;
    g.device_id("ghost");
    g.waypoints().push_back(waypoint(hover_, 0));
    goal_.write(g, goal_.nextFresh());
    msg::DriveControl c;
    c.enable(true);  // a no-op on a running drive (and ignored by the planner)
    c.reason("storm: seq high");
    control_.write(c, control_.nextFresh());
    if (!velocity_.acked(timeout) || !goal_.acked(timeout) || !control_.acked(timeout)) return false;
    const uint64_t before = countersOf(s, "plant-sim")["commands_rejected"];
    return waitFor(
        [&] {
          msg::CoilCommand cc = coilCommand(kNaN, 0);
          coil_.write(cc, coil_.nextFresh());
          return countersOf(s, "plant-sim")["commands_rejected"] > before;
        },
        timeout);
  }

  void start(double seconds) {
    running_ = true;
    thread_ = std::thread([this, seconds] { run(seconds); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  uint64_t unacknowledgedBursts() const { return unacked_.load(); }

 private:
  rdds::Node& node_;
  Vec3 hover_;
  fdds::Publisher* publisher_;  // deleted with the storm node (after the writers)

 public:  // the test reads their tallies
  StormWriter<msg::VelocityCommandPubSubType> velocity_;
  StormWriter<msg::PositionGoalPubSubType> goal_;
  StormWriter<msg::DriveControlPubSubType> control_;
  StormWriter<msg::RotatingFieldSetpointPubSubType> setpoint_;
  StormWriter<msg::CoilCommandPubSubType> coil_;
  StormWriter<msg::MagnetSetpointPubSubType> magnet_setpoint_;
  StormWriter<msg::MagnetTaskPubSubType> magnet_task_;

 private:
  static msg::Waypoint waypoint(const Vec3& p, double speed) {
    msg::Waypoint w;
    w.position(rdds::toMsg(p));
    w.speed(speed);
    return w;
  }
  static msg::CoilCommand coilCommand(double i0, double rate0) {
    msg::CoilCommand c;
    c.header().frame_id("coils");
    c.current()[0] = i0;
    c.current_rate()[0] = rate0;
    c.enabled(true);
    return c;
  }

  // One burst of `n` samples at 10 kHz; make(i, fresh) fills sample i, stale ones every `stale_every`-th.
  template <class W, class Make>
  void burst(W& w, int n, int stale_every, Make make) {
    auto t = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i, ++k_) {
      const bool stale = stale_every > 0 && k_ % stale_every == 0;
      typename W::T sample = make(k_, !stale);
      w.write(sample, stale ? staleSeq(w.top(), static_cast<int>(k_)) : w.nextFresh());
      t += kBurstSpacing;
      std::this_thread::sleep_until(t);
    }
  }
  template <class W>
  void settle(W& w) {
    if (!w.acked(1000ms)) ++unacked_;
  }

  void run(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto next = std::chrono::steady_clock::now();
    while (running_ && std::chrono::steady_clock::now() < end) {
      // Velocity commands: content to reject when fresh; a plain zero velocity (would override the hold) when stale.
      burst(velocity_, 8, 3, [&](uint64_t k, bool fresh) {
        msg::VelocityCommand v;
        v.device_id("swimmer1");
        v.velocity(vec(0, 0, 0));
        if (!fresh) return v;
        switch (k % 9) {
          case 0: v.device_id("ghost"); v.velocity(vec(1e-4, 0, 0)); break;
          case 1: v.velocity(vec(kNaN, 0, 0)); break;
          case 2: v.velocity(vec(0, kInf, 0)); break;
          case 3: v.velocity(vec(0, 0, -kInf)); break;
          case 4: v.velocity(vec(1e300, 0, 0)); break;
          case 5: v.timeout(-1.0); break;
          case 6: v.timeout(kNaN); break;
          case 7: v.timeout(kInf); break;
          default: v.device_id(""); break;
        }
        return v;
      });
      // Goals: content to reject when fresh; a goal 1 mm away (would move the swimmer) when stale.
      burst(goal_, 8, 3, [&](uint64_t k, bool fresh) {
        msg::PositionGoal g;
        g.device_id("swimmer1");
        g.hold_last(true);
        if (!fresh) {
          g.waypoints().push_back(waypoint(hover_ + Vec3(1e-3, 0, 0), 2e-4));
          return g;
        }
        switch (k % 9) {
          case 0: g.device_id("ghost"); g.waypoints().push_back(waypoint(hover_, 0)); break;
          case 1: g.waypoints().push_back(waypoint(Vec3(kNaN, 0, 0), 0)); break;
          case 2: g.waypoints().push_back(waypoint(Vec3(0, 0, kInf), 0)); break;
          case 3: g.waypoints().push_back(waypoint(hover_, -1e-4)); break;
          case 4: g.waypoints().push_back(waypoint(hover_, kNaN)); break;
          case 5: g.waypoints().push_back(waypoint(hover_, 1.0)); break;  // 1 m/s: above max_speed
          case 6: g.waypoints().push_back(waypoint(hover_, 0)); g.tolerance(-1e-5); break;
          case 7: g.waypoints().push_back(waypoint(hover_, 0)); g.tolerance(kNaN); break;
          default:  // the longest path the type allows, its last waypoint not finite
            for (int i = 0; i < 255; ++i) g.waypoints().push_back(waypoint(hover_, 0));
            g.waypoints().push_back(waypoint(Vec3(0, -kInf, 0), 0));
            break;
        }
        return g;
      });
      // DriveControl has no content to reject: stops, all stale (the writer's one fresh sample was the enable).
      burst(control_, 8, 1, [&](uint64_t, bool) {
        msg::DriveControl c;
        c.enable(false);
        c.reason("storm: stale stop");
        return c;
      });
      settle(velocity_);
      settle(goal_);
      settle(control_);
      // Field setpoints: only content to reject (the drive hears this writer only while the planner does not own
      // the topic, so a seq it never saw proves nothing: no valid-looking ones), fresh and stale seqs mixed.
      burst(setpoint_, 4, 4, [&](uint64_t k, bool) {
        msg::RotatingFieldSetpoint sp;
        sp.device_id("swimmer1");
        sp.axis(vec(0, 0, 1));
        sp.angular_velocity(60);
        sp.magnitude(0.008);
        sp.phase_reference(vec(0, 0, 0));
        sp.enable(true);
        switch (k % 10) {
          case 0: sp.axis(vec(kNaN, 0, 1)); break;
          case 1: sp.axis(vec(0, 0, 0)); break;           // zero axis
          case 2: sp.axis(vec(0, 0, 2)); break;           // not a unit vector
          case 3: sp.angular_velocity(kInf); break;
          case 4: sp.angular_velocity(-1e9); break;       // |Omega| far above max_omega
          case 5: sp.magnitude(-0.008); break;
          case 6: sp.magnitude(kNaN); break;
          case 7: sp.magnitude(10.0); break;              // 10 T
          case 8: sp.phase_reference(vec(0, 0, 1)); break;  // parallel to the axis
          default: sp.device_id("ghost"); sp.phase_reference(vec(kNaN, kNaN, kNaN)); break;
        }
        return sp;
      });
      settle(setpoint_);
      // Coil commands (best effort, to the plant): content to reject when fresh; amplifiers off when stale.
      burst(coil_, 24, 4, [&](uint64_t k, bool fresh) {
        if (!fresh) {
          msg::CoilCommand off = coilCommand(0, 0);
          off.enabled(false);
          return off;
        }
        switch (k % 8) {
          case 0: return coilCommand(kNaN, 0);
          case 1: return coilCommand(kInf, 0);
          case 2: return coilCommand(-1e9, 0);       // far beyond the peak rating
          case 3: return coilCommand(0, -1e12);      // a current rate no amplifier reaches
          default: {
            msg::CoilCommand c = coilCommand(0.5, 0);  // a schedule the amplifiers must not play
            c.schedule().resize(k % 8 == 7 ? 256 : 2);
            c.schedule_period(k % 8 == 4 ? -1e-3 : 1e-3);
            c.safe_ramp_time(k % 8 == 5 ? kNaN : 0.02);
            if (k % 8 >= 6) c.schedule().back().current()[2] = k % 8 == 6 ? kNaN : 1e6;
            return c;
          }
        }
      });
      // Magnet topics: nobody reads them in the coil stack; sent so that nothing else does either.
      burst(magnet_setpoint_, 4, 4, [&](uint64_t, bool) {
        msg::MagnetSetpoint m;
        m.device_id("ghost");
        m.position(vec(kNaN, 0, 0));
        m.rotation_axis(vec(0, 0, 0));
        m.angular_velocity(kInf);
        m.enable(true);
        return m;
      });
      burst(magnet_task_, 8, 4, [&](uint64_t, bool) {
        msg::MagnetTask t;
        t.device_id("ghost");
        t.spin_rate(-kInf);
        t.distance(kNaN);
        t.enable(true);
        return t;
      });
      settle(magnet_task_);
      next += kCyclePeriod;
      std::this_thread::sleep_until(next);
      ++cycles_;
    }
    running_ = false;
  }

 public:
  std::atomic<uint64_t> cycles_{0};

 private:
  std::atomic<bool> running_{false};
  std::atomic<uint64_t> unacked_{0};
  uint64_t k_ = 1;
  std::thread thread_;
};

// Every sample the plant publishes of the coils, the drive's and the planner's status, while a flag is up.
struct Watch {
  std::mutex mutex;
  std::vector<double> limit;
  std::array<double, 3> max_current{0, 0, 0};
  uint64_t coil_samples = 0, over_limit = 0;
  uint32_t fault_flags = 0;
  uint64_t drive_samples = 0, drive_not_running = 0;
  uint64_t planner_samples = 0, planner_not_position = 0;
  std::atomic<bool> on{false};
};

double maxDeviation(const std::vector<TimedPosition>& r, const Vec3& ref, int axis = -1) {
  double m = 0;
  for (const auto& p : r) m = std::max(m, axis < 0 ? (p.p - ref).norm() : std::abs(p.p[axis] - ref[axis]));
  return m;
}

// Largest distance from `ref` of the means over consecutive `window` s of the record: the helix centre circles
// with the rotating field (tens of um at the hover's rate), the window's mean is where it hovers.
double maxWindowedDeviation(const std::vector<TimedPosition>& r, const Vec3& ref, double window) {
  double m = 0;
  std::size_t i = 0;
  while (i < r.size()) {
    Vec3 sum = Vec3::Zero();
    std::size_t n = 0, j = i;
    for (; j < r.size() && r[j].t < r[i].t + window; ++j, ++n) sum += r[j].p;
    if (j == r.size() && r.back().t - r[i].t < 0.5 * window) break;  // a short last window: too few turns
    m = std::max(m, (sum / static_cast<double>(n) - ref).norm());
    i = j;
  }
  return m;
}

}  // namespace

TEST(Storm, HoverHoldsAndEveryRejectionIsCounted) {
  const double storm_s = stormSeconds();
  StackOptions o;
  o.name = "storm";
  o.sim_clock = false;  // real time, as on a rig: the storm's bursts are wall-clock rates
  o.start_localization = true;
  BenchStack s(o);
  s.waitReady(30.0);

  Watch watch;
  watch.limit = continuousCurrentLimits();
  auto coil_reader = s.node().makeReader<msg::CoilStatePubSubType>(
      rdds::topic::kCoilState, "stream", [&](const msg::CoilState& c, const auto&) {
        if (!watch.on) return;
        std::lock_guard<std::mutex> lock(watch.mutex);
        ++watch.coil_samples;
        bool over = false;
        for (int k = 0; k < 3; ++k) {
          const double a = std::abs(c.current()[k]);
          watch.max_current[k] = std::max(watch.max_current[k], std::isfinite(a) ? a : kInf);
          over = over || !(a <= watch.limit[k]);
        }
        watch.over_limit += over ? 1 : 0;
        watch.fault_flags |= c.fault_flags();
      });
  auto drive_reader = s.node().makeReader<msg::DriveStatusPubSubType>(
      rdds::topic::kDriveStatus, "stream", [&](const msg::DriveStatus& d, const auto&) {
        if (!watch.on) return;
        std::lock_guard<std::mutex> lock(watch.mutex);
        ++watch.drive_samples;
        watch.drive_not_running += d.mode() != msg::DRIVE_RUNNING ? 1 : 0;
      });
  auto planner_reader = s.node().makeReader<msg::PlannerStatusPubSubType>(
      rdds::topic::kPlannerStatus, "stream", [&](const msg::PlannerStatus& p, const auto&) {
        if (!watch.on) return;
        std::lock_guard<std::mutex> lock(watch.mutex);
        ++watch.planner_samples;
        watch.planner_not_position += p.mode() != msg::PLANNER_POSITION ? 1 : 0;
      });

  // The undisturbed hover: held in closed loop, settled, then recorded.
  const Vec3 goal = holdWhereItIs(s, 3);
  s.advance(3);
  ASSERT_GT(currentEnvelope(s, 0.5), 0.3) << "coils not running before the storm\n" << s.logs();
  const auto undisturbed = s.record(5.0);
  ASSERT_GT(undisturbed.size(), 100u) << s.logs();
  Vec3 ref = Vec3::Zero();
  for (const auto& p : undisturbed) ref += p.p;
  ref /= static_cast<double>(undisturbed.size());
  const double undisturbed_dev = maxDeviation(undisturbed, ref);

  rdds::Node storm_node("storm");
  Storm storm(storm_node, goal);
  ASSERT_TRUE(storm.matched(20000ms)) << "the storm's writers were not matched by the services\n" << s.logs();
  ASSERT_TRUE(waitFor([&] {
    return !countersOf(s, "plant-sim").empty() && !countersOf(s, "coil-drive").empty() &&
           !countersOf(s, "field-planner").empty();
  }, 10000ms)) << "no health from a service\n" << s.logs();
  const auto plant0 = countersOf(s, "plant-sim"), drive0 = countersOf(s, "coil-drive"),
             planner0 = countersOf(s, "field-planner");

  watch.on = true;
  ASSERT_TRUE(storm.prime(s, 10000ms)) << "the storm's first samples never reached the services\n" << s.logs();
  storm.start(storm_s);
  const auto during = s.record(storm_s + 1.0);  // the storm, and a second after it
  storm.stop();
  watch.on = false;

  // Alive, every one of them.
  EXPECT_TRUE(s.plant()->running()) << s.logs();
  EXPECT_TRUE(s.drive()->running()) << s.logs();
  EXPECT_TRUE(s.planner()->running()) << s.logs();
  EXPECT_TRUE(s.localization()->running()) << s.logs();

  // Health after the storm: the counters stop changing once every sample is handled (1 Hz health).
  std::map<std::string, uint64_t> plant1, drive1, planner1;
  int stable = 0;
  for (int i = 0; i < 20 && stable < 2; ++i) {
    std::this_thread::sleep_for(1100ms);
    const auto p = countersOf(s, "plant-sim"), d = countersOf(s, "coil-drive"), q = countersOf(s, "field-planner");
    const bool same = delta(q, planner1, "rejected_commands") == 0 && delta(d, drive1, "rejected_setpoints") == 0 &&
                      delta(p, plant1, "commands_rejected") == 0 && !planner1.empty();
    stable = same ? stable + 1 : 0;
    plant1 = p;
    drive1 = d;
    planner1 = q;
  }
  for (const char* svc : {"plant-sim", "coil-drive", "field-planner"})
    EXPECT_LT(s.healthOf(svc).back().counters().size(), 32u) << svc << ": health counters at the bound (some unseen)";

  const std::string vt = rdds::topic::kVelocityCommand, gt = rdds::topic::kPositionGoal, ct = rdds::topic::kDriveControl,
                    st = rdds::topic::kFieldSetpoint, kt = rdds::topic::kCoilCommand;
  const uint64_t planner_rejected = delta(planner1, planner0, "rejected_commands");
  const uint64_t planner_stale_v = delta(planner1, planner0, "stale_seq:" + vt),
                 planner_stale_g = delta(planner1, planner0, "stale_seq:" + gt),
                 planner_stale_c = delta(planner1, planner0, "stale_seq:" + ct);
  const uint64_t drive_stale_c = delta(drive1, drive0, "stale_seq:" + ct),
                 drive_rejected = delta(drive1, drive0, "rejected_setpoints"),
                 drive_stale_s = delta(drive1, drive0, "stale_seq:" + st);
  const uint64_t plant_rejected = delta(plant1, plant0, "commands_rejected"),
                 plant_stale = delta(plant1, plant0, "stale_seq:" + kt);

  const double storm_dev = maxDeviation(during, ref), storm_dz = maxDeviation(during, ref, 2);
  std::printf("[storm] %.0f s of storm (%llu cycles, bursts at 10 kHz), %llu unacknowledged bursts\n", storm_s,
              static_cast<unsigned long long>(storm.cycles_.load()),
              static_cast<unsigned long long>(storm.unacknowledgedBursts()));
  auto line = [](const char* topic, uint64_t fresh, uint64_t stale, const std::string& counted) {
    std::printf("[storm] %-34s sent %6llu invalid + %6llu stale seq; counted %s\n", topic,
                static_cast<unsigned long long>(fresh), static_cast<unsigned long long>(stale), counted.c_str());
  };
  line(vt.c_str(), storm.velocity_.fresh(), storm.velocity_.stale(),
       "planner stale_seq " + std::to_string(planner_stale_v));
  line(gt.c_str(), storm.goal_.fresh(), storm.goal_.stale(), "planner stale_seq " + std::to_string(planner_stale_g));
  std::printf("[storm] %-34s planner rejected_commands %llu (velocity + goal invalid: %llu)\n", "",
              static_cast<unsigned long long>(planner_rejected),
              static_cast<unsigned long long>(storm.velocity_.fresh() + storm.goal_.fresh()));
  line(ct.c_str(), storm.control_.fresh(), storm.control_.stale(),
       "planner stale_seq " + std::to_string(planner_stale_c) + ", drive stale_seq " + std::to_string(drive_stale_c) +
           " (the 1 fresh one: the enable, a no-op)");
  line(st.c_str(), storm.setpoint_.fresh(), storm.setpoint_.stale(),
       "drive rejected_setpoints " + std::to_string(drive_rejected) + " + stale_seq " + std::to_string(drive_stale_s) +
           " (hears the owner, the planner)");
  line(kt.c_str(), storm.coil_.fresh(), storm.coil_.stale(),
       "plant commands_rejected " + std::to_string(plant_rejected) + " + stale_seq " + std::to_string(plant_stale) +
           " (best effort)");
  line(rdds::topic::kMagnetSetpoint, storm.magnet_setpoint_.fresh(), storm.magnet_setpoint_.stale(), "(no reader)");
  line(rdds::topic::kMagnetTask, storm.magnet_task_.fresh(), storm.magnet_task_.stale(), "(no reader)");
  {
    std::lock_guard<std::mutex> lock(watch.mutex);
    std::printf("[storm] coil current max |I| = %.3f / %.3f / %.3f A over %llu coil-state samples (limit %.1f A), "
                "fault flags 0x%x\n",
                watch.max_current[0], watch.max_current[1], watch.max_current[2],
                static_cast<unsigned long long>(watch.coil_samples), watch.limit[2], watch.fault_flags);
    std::printf("[storm] drive not running in %llu of %llu status samples, planner not in position mode in %llu of "
                "%llu\n",
                static_cast<unsigned long long>(watch.drive_not_running),
                static_cast<unsigned long long>(watch.drive_samples),
                static_cast<unsigned long long>(watch.planner_not_position),
                static_cast<unsigned long long>(watch.planner_samples));
  }
  auto axes = [&](const char* what, const std::vector<TimedPosition>& r) {
    const Vec3 v = fitVelocity(r);
    std::printf("[storm] %s: max |dx| %.1f |dy| %.1f |dz| %.1f um from the undisturbed mean; drift %.2f %.2f %.2f um/s; "
                "from the goal %.1f um at the end\n",
                what, maxDeviation(r, ref, 0) * 1e6, maxDeviation(r, ref, 1) * 1e6, maxDeviation(r, ref, 2) * 1e6,
                v.x() * 1e6, v.y() * 1e6, v.z() * 1e6, (r.back().p - goal).norm() * 1e6);
  };
  axes("undisturbed", undisturbed);
  axes("storm", during);
  std::printf("[storm] hover: undisturbed max deviation from its mean %.1f um (5 s); during the storm %.1f um "
              "(altitude %.1f um), bound %.0f um; means over 0.5 s: undisturbed %.1f um, storm %.1f um\n",
              undisturbed_dev * 1e6, storm_dev * 1e6, storm_dz * 1e6, kHoverBound * 1e6,
              maxWindowedDeviation(undisturbed, ref, 0.5) * 1e6, maxWindowedDeviation(during, ref, 0.5) * 1e6);

  // Every rejection counted: exactly on the reliable command topics (every burst acknowledged).
  EXPECT_EQ(storm.unacknowledgedBursts(), 0u) << "a burst was not acknowledged: the exact counts below may be short";
  EXPECT_EQ(planner_rejected, storm.velocity_.fresh() + storm.goal_.fresh());
  EXPECT_EQ(planner_stale_v, storm.velocity_.stale());
  EXPECT_EQ(planner_stale_g, storm.goal_.stale());
  EXPECT_EQ(planner_stale_c, storm.control_.stale());
  EXPECT_EQ(drive_stale_c, storm.control_.stale());
  EXPECT_GT(storm.control_.stale(), 0u);
  // The setpoints reach the drive only while the planner does not own the topic; what does is rejected.
  EXPECT_LE(drive_rejected + drive_stale_s, storm.setpoint_.sent());
  // Best effort: not every coil command reaches the plant, each one that does is rejected and counted.
  EXPECT_GT(plant_rejected, 0u);
  EXPECT_LE(plant_rejected, storm.coil_.fresh());
  EXPECT_GT(plant_stale, 0u);
  EXPECT_LE(plant_stale, storm.coil_.stale());
  EXPECT_EQ(storm.velocity_.refused() + storm.goal_.refused() + storm.control_.refused() + storm.setpoint_.refused() +
                storm.coil_.refused(),
            0u);

  // Nothing moved: the currents within the rating, the modes held, the swimmer where it was.
  {
    std::lock_guard<std::mutex> lock(watch.mutex);
    EXPECT_GT(watch.coil_samples, static_cast<uint64_t>(50 * storm_s)) << "too few coil-state samples watched";
    EXPECT_EQ(watch.over_limit, 0u);
    EXPECT_EQ(watch.fault_flags & 0x5u, 0u) << "current limit or peak trip flagged by the amplifiers";
    EXPECT_EQ(watch.drive_not_running, 0u);
    EXPECT_EQ(watch.planner_not_position, 0u);
  }
  ASSERT_GT(during.size(), static_cast<size_t>(50 * storm_s)) << s.logs();
  EXPECT_LT(storm_dev, kHoverBound) << s.logs();
}
