#pragma once
// What the magnet scenario records (plain structs the DDS adapter fills) and its CSV export. t is scenario time
// [s]: the sample's source stamp minus the scenario start (model time on the simulated clock).
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag::bench {

struct DeviceTruthSample {          // rotamag/device/ground_truth
  double t = 0;
  std::string device_id;
  Vec3 position = Vec3::Zero();     // device centre [m]
  Vec3 velocity = Vec3::Zero();     // [m/s]
  Vec3 force = Vec3::Zero();        // magnetic force on the device [N]
};

struct MagnetStateSample {          // rotamag/magnet/state
  double t = 0;
  Vec3 position = Vec3::Zero();     // magnet centre [m]
  Vec3 spin_axis = Vec3::UnitX();   // world: orientation x the holder's spin axis
  double spin_rate = 0;             // [rad/s], signed about spin_axis
  Vec3 dipole = Vec3::Zero();       // [A m^2]
};

struct MagnetStatusSample {         // rotamag/magnet/planner_status
  double t = 0;
  bool active = false;
  Vec3 field_axis = Vec3::Zero();   // commanded w_h
  Vec3 magnet_target = Vec3::Zero();
  double spin_rate = 0;             // commanded [rad/s]
  double sync_limit = 0;            // [rad/s]
  int step_outs = 0;
  std::string note;
};

struct MagnetDriveSample {          // rotamag/magnet/drive_status
  double t = 0;
  int mode = 0;
  double spin_rate = 0;
  bool retracting = false;
  unsigned long long rejected_setpoints = 0;
};

struct TaskSample {                 // a task sent on rotamag/magnet/task
  double t = 0;
  int segment = 0;
  Vec3 device_start = Vec3::Zero(); // the device position its relative positions were added to [m]
};

struct MagnetRecording {
  std::vector<DeviceTruthSample> truth;
  std::vector<MagnetStateSample> magnet;
  std::vector<MagnetStatusSample> planner;
  std::vector<MagnetDriveSample> drive;
  std::vector<TaskSample> tasks;
  std::vector<std::pair<double, Vec3>> poses;  // rotamag/device/pose of the scenario's device (t, position)
};

// truth.csv, magnet_state.csv, planner_status.csv, drive_status.csv, tasks.csv, poses.csv in `dir`; returns
// the paths written. Throws std::runtime_error if a file cannot be written.
std::vector<std::string> writeMagnetCsv(const MagnetRecording& rec, const std::string& dir);

}  // namespace rotamag::bench
