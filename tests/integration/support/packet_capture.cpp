#include "packet_capture.h"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "lab_network.h"

namespace rotamag::testing {

bool PacketCapture::available() { return ::access("/usr/bin/dumpcap", X_OK) == 0 && ::access("/usr/bin/tshark", X_OK) == 0; }

PacketCapture::PacketCapture(const std::vector<std::string>& interfaces, const std::string& filter, int snaplen,
                             const std::string& file)
    : file_(file) {
  std::vector<std::string> argv{"/usr/bin/dumpcap", "-q", "-w", file};
  for (const auto& i : interfaces) {
    argv.insert(argv.end(), {"-i", i});
    if (!filter.empty()) argv.insert(argv.end(), {"-f", filter});
    if (snaplen > 0) argv.insert(argv.end(), {"-s", std::to_string(snaplen)});
  }
  const std::string log = file + ".log";
  dumpcap_ = std::make_unique<ServiceProcess>("dumpcap", argv, std::map<std::string, std::string>{}, log);
  // dumpcap reports "File: <name>" once its capture runs (and writes the section header right away).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (std::chrono::steady_clock::now() < end) {
    if (!dumpcap_->running()) throw std::runtime_error("dumpcap exited:\n" + dumpcap_->logTail());
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    if (ss.str().find("File:") != std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // every interface open
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("dumpcap did not start capturing within 15 s:\n" + dumpcap_->logTail());
}

PacketCapture::~PacketCapture() { stop(); }

void PacketCapture::stop() {
  if (dumpcap_) dumpcap_->stop(10.0);
}

std::vector<std::vector<std::string>> tsharkFields(const std::string& file, const std::string& display_filter,
                                                   const std::vector<std::string>& fields) {
  std::string cmd = "/usr/bin/tshark -n -r '" + file + "'";
  if (!display_filter.empty()) cmd += " -Y '" + display_filter + "'";
  cmd += " -T fields -E separator=/t -E occurrence=a -E aggregator=,";
  for (const auto& f : fields) cmd += " -e " + f;
  cmd += " 2>/dev/null";
  int status = 0;
  const std::string out = shellOutput(cmd, &status);
  if (status != 0) throw std::runtime_error("tshark failed (" + std::to_string(status) + "): " + cmd);
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> row;
    size_t start = 0;
    for (;;) {
      const size_t tab = line.find('\t', start);
      row.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    row.resize(fields.size());
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace rotamag::testing
