#include "rotamag/bench/domain.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/file.h>

#include <cerrno>
#include <string>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace rotamag::bench {

int rtpsDiscoveryPort(int domain) { return 7400 + 250 * domain + 10; }

int sharedMemoryDiscoveryPort(int domain) { return 7400 + 250 * domain; }

namespace {

// A live participant of the domain holds LOCK_SH on the port's "_sl" file; an exclusive try fails while one does.
bool sharedMemoryPortInUse(int domain) {
  const std::string lock = "/dev/shm/fastrtps_port" + std::to_string(sharedMemoryDiscoveryPort(domain)) + "_sl";
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // never used, or cleaned up
  const bool in_use = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases our lock if we got it
  return in_use;
}

}  // namespace

bool domainLooksFree(int domain) {
  if (sharedMemoryPortInUse(domain)) return false;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return true;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(rtpsDiscoveryPort(domain)));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool free = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  return free;
}

int pickDomainId(int pid) {
  const int first = kBenchDomainFirst + (pid % kBenchDomainCount + kBenchDomainCount) % kBenchDomainCount;
  for (int i = 0; i < kBenchDomainCount; ++i) {
    const int d = kBenchDomainFirst + (first - kBenchDomainFirst + i) % kBenchDomainCount;
    if (domainLooksFree(d)) return d;
  }
  return first;
}

}  // namespace rotamag::bench
