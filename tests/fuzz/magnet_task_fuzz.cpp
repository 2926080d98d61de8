// Fuzz target: the magnet planner's task validation (services/field_planner MagnetPlanner::task, the DDS-free
// mirror of idl/magnet.idl MagnetTask: placement and profile enum bytes out of range included, paths and
// trajectories of any length, NaN/inf/huge fields), with poses, magnet states and steps, on the shipped
// planner_magnet.yaml. Then:
//   a rejected task -> reported with a non-empty reason;
//   every magnet setpoint the planner emits -> finite, a unit rotation axis, a spin rate >= 0.
#include "fuzz_support.h"
#include "rotamag/config/coil_config.h"  // configPath
#include "rotamag/planner/magnet_planner_config.h"

using namespace rotamag;

namespace {

struct CheckingSink : MagnetPlannerSink {
  void setpoint(const MagnetPlannerSetpoint& sp) override {
    if (!sp.enable) return;
    fuzz::fuzzCheck(sp.magnet_position.allFinite(), "magnet setpoint position not finite");
    fuzz::fuzzCheck(sp.rotation_axis.allFinite() && std::abs(sp.rotation_axis.norm() - 1) < 1e-3,
                    "magnet setpoint rotation axis not a finite unit vector");
    fuzz::fuzzCheck(std::isfinite(sp.angular_velocity) && sp.angular_velocity >= 0,
                    "magnet setpoint spin rate not finite/>= 0");
    fuzz::fuzzCheck(sp.device_position.allFinite(), "magnet setpoint device position not finite");
  }
  void status(const MagnetPlannerStatus&) override {}
  void count(const char*) override {}
  void error(const std::string& m) override { fuzz::fuzzCheck(!m.empty(), "an empty rejection reason"); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const MagnetPlannerConfig config = loadMagnetPlannerConfig(configPath("planner_magnet.yaml"));
  fuzz::ByteReader in(data, size);
  CheckingSink sink;
  int64_t now = 0;
  MagnetPlanner planner(config, now);
  for (int op = 0; op < 16 && in.remaining() > 0; ++op) {
    switch (in.byte() % 5) {
      case 0: {
        MagnetTask t;
        t.device_id = in.byte() % 4 == 0 ? in.text(40) : config.active_device;
        t.placement = static_cast<MagnetPlacement>(in.byte() % 4);
        t.field_axis = in.byte() % 2 ? in.axis() : Vec3::Zero();
        t.direction = in.byte() % 2 ? in.vec3() : Vec3::Zero();
        t.path.resize(in.byte() % 5);
        for (Vec3& p : t.path) p = in.vec3(0.05);
        t.offset = in.vec3(0.15);
        t.trajectory.resize(in.byte() % 5);
        for (TrajectoryWaypoint& w : t.trajectory) {
          w.position = Vec3(0, 0, 0.15) + in.vec3(0.1);
          w.speed = in.number(0.01);
        }
        t.actuator_axis = in.axis();
        t.distance = in.number(0.15);
        t.spin_rate = in.number(2.0);
        t.profile = static_cast<SpinProfile>(in.byte() % 4);
        t.allow_step_out = in.boolean();
        t.duration = in.number(5.0);
        t.enable = in.byte() % 8 != 0;
        planner.task(t, now, sink);
        break;
      }
      case 1:
        planner.pose(in.byte() % 4 == 0 ? in.text(40) : config.active_device, in.vec3(0.05), now, now);
        break;
      case 2:
        planner.magnetState(Vec3(0, 0, 0.15) + in.vec3(0.1), now);
        break;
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
