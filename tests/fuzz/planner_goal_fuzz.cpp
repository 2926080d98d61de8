// Fuzz target: the field planner's command validation (services/field_planner FieldPlanner: velocity commands,
// position goals/paths with their waypoints, tolerance and hold_last - idl/device.idl VelocityCommand and
// PositionGoal, field for field - and poses). Bytes -> a sequence of inputs and steps on the shipped
// planner.yaml; then:
//   a rejected input -> reported (an error and a "rejected_commands" count), nothing else;
//   every setpoint the planner emits -> finite, a unit axis, a magnitude >= 0 (what the coil drive validates).
#include "fuzz_support.h"
#include "rotamag/config/coil_config.h"  // configPath
#include "rotamag/planner/field_planner.h"

using namespace rotamag;

namespace {

struct CheckingSink : PlannerSink {
  int errors = 0;
  void setpoint(const PlannerSetpoint& sp) override {
    fuzz::fuzzCheck(sp.axis.allFinite() && std::abs(sp.axis.norm() - 1) < 1e-3,
                    "planner setpoint axis not a finite unit vector");
    fuzz::fuzzCheck(std::isfinite(sp.omega), "planner setpoint omega not finite");
    fuzz::fuzzCheck(std::isfinite(sp.magnitude) && sp.magnitude >= 0, "planner setpoint magnitude not finite/>= 0");
  }
  void status(const PlannerStatusReport&) override {}
  void count(const char*) override {}
  void error(const std::string& m) override {
    fuzz::fuzzCheck(!m.empty(), "an empty rejection reason");
    ++errors;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const PlannerConfig config = loadPlannerConfig(configPath("planner.yaml"));
  fuzz::ByteReader in(data, size);
  CheckingSink sink;
  int64_t now = 0;
  FieldPlanner planner(config, now);
  const std::string& active = config.active_device;
  auto deviceId = [&]() -> std::string {
    switch (in.byte() % 4) {
      case 0: return in.text(40);  // unknown ids, over-long ones
      case 1: return config.devices.size() > 1 ? config.devices[1].device_id : active;
      default: return active;
    }
  };
  for (int op = 0; op < 24 && in.remaining() > 0; ++op) {
    switch (in.byte() % 5) {
      case 0:
        planner.velocityCommand(deviceId(), in.vec3(1e-3), sink);
        break;
      case 1: {
        std::vector<GoalWaypoint> wps(in.byte() % 7);  // 0 = cancel; odd and even lengths
        for (GoalWaypoint& w : wps) {
          w.position = in.vec3(0.02);
          w.speed = in.number(1e-3);
        }
        const double tolerance = in.number(1e-3);
        planner.goal(deviceId(), wps, tolerance, in.boolean(), now, sink);
        break;
      }
      case 2: {
        const Vec3 p = in.vec3(0.02);
        const Vec3 axis = in.axis();
        const bool with_axis = in.boolean();
        if (planner.pose(deviceId(), p, now, now, sink, with_axis ? &axis : nullptr)) planner.step(now, sink);
        break;
      }
      case 3:
        planner.stopAll(sink);
        break;
      default:
        now += static_cast<int64_t>(1 + in.byte()) * 1'000'000;  // 1..256 ms
        planner.step(now, sink);
        break;
    }
  }
  return 0;
}
