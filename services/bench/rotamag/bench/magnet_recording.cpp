#include "rotamag/bench/magnet_recording.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rotamag::bench {

namespace {

std::string v3(const Vec3& v) {
  char b[128];
  std::snprintf(b, sizeof(b), "%.9g,%.9g,%.9g", v.x(), v.y(), v.z());
  return b;
}

class Csv {
 public:
  Csv(const std::string& dir, const std::string& name, const std::string& header, std::vector<std::string>& written)
      : path_((std::filesystem::path(dir) / name).string()), out_(path_) {
    if (!out_) throw std::runtime_error("cannot write " + path_);
    out_.precision(10);
    out_ << header << "\n";
    written.push_back(path_);
  }
  std::ofstream& out() { return out_; }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace

std::vector<std::string> writeMagnetCsv(const MagnetRecording& rec, const std::string& dir) {
  std::vector<std::string> written;
  {
    Csv c(dir, "ground_truth.csv", "t,device_id,x,y,z,vx,vy,vz,fx,fy,fz", written);
    for (const auto& s : rec.truth)
      c.out() << s.t << "," << s.device_id << "," << v3(s.position) << "," << v3(s.velocity) << "," << v3(s.force) << "\n";
  }
  {
    Csv c(dir, "magnet_state.csv", "t,x,y,z,axis_x,axis_y,axis_z,spin_rate,mx,my,mz", written);
    for (const auto& s : rec.magnet)
      c.out() << s.t << "," << v3(s.position) << "," << v3(s.spin_axis) << "," << s.spin_rate << "," << v3(s.dipole) << "\n";
  }
  {
    Csv c(dir, "planner_status.csv", "t,active,wh_x,wh_y,wh_z,target_x,target_y,target_z,spin_rate,sync_limit,step_outs,note",
          written);
    for (const auto& s : rec.planner)
      c.out() << s.t << "," << s.active << "," << v3(s.field_axis) << "," << v3(s.magnet_target) << "," << s.spin_rate << ","
              << s.sync_limit << "," << s.step_outs << ",\"" << s.note << "\"\n";
  }
  {
    Csv c(dir, "drive_status.csv", "t,mode,spin_rate,retracting,rejected_setpoints", written);
    for (const auto& s : rec.drive)
      c.out() << s.t << "," << s.mode << "," << s.spin_rate << "," << s.retracting << "," << s.rejected_setpoints << "\n";
  }
  {
    Csv c(dir, "tasks.csv", "t,segment,device_x,device_y,device_z", written);
    for (const auto& s : rec.tasks) c.out() << s.t << "," << s.segment << "," << v3(s.device_start) << "\n";
  }
  {
    Csv c(dir, "poses.csv", "t,x,y,z", written);
    for (const auto& [t, p] : rec.poses) c.out() << t << "," << v3(p) << "\n";
  }
  return written;
}

}  // namespace rotamag::bench
