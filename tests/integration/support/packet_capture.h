#pragma once
// Test support: a packet capture with Debian's dumpcap (the capture engine of Wireshark/tshark) on interfaces of
// the root network namespace, and its reading with tshark's dissectors (RTPS included) into rows of fields.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "service_process.h"

namespace rotamag::testing {

class PacketCapture {
 public:
  // Starts dumpcap on `interfaces` with the BPF `filter` (empty: everything), `snaplen` bytes per packet (0: whole
  // packets), writing `file`; waits (bounded) until it captures. Throws when dumpcap does not start.
  PacketCapture(const std::vector<std::string>& interfaces, const std::string& filter, int snaplen,
                const std::string& file);
  ~PacketCapture();  // stop()
  void stop();       // SIGTERM: dumpcap flushes the file and exits
  const std::string& file() const { return file_; }
  static bool available();  // dumpcap and tshark are installed

 private:
  std::string file_;
  std::unique_ptr<ServiceProcess> dumpcap_;
};

// tshark -r `file` [-Y display_filter] -T fields -e f1 -e f2 ...: one row per packet, one string per field
// (several values of a field joined by ','). Throws when tshark fails.
std::vector<std::vector<std::string>> tsharkFields(const std::string& file, const std::string& display_filter,
                                                   const std::vector<std::string>& fields);

}  // namespace rotamag::testing
