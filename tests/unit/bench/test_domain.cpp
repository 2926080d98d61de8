// Fresh DDS domain choice for a bench run.
#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/file.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "rotamag/bench/domain.h"

using namespace rotamag::bench;

TEST(Domain, WellKnownPortMapping) {
  // RTPS 2.x 9.6.1.1: PB 7400 + DG 250 x domain + d1 10 (metatraffic unicast, participant 0).
  EXPECT_EQ(rtpsDiscoveryPort(0), 7410);
  EXPECT_EQ(rtpsDiscoveryPort(100), 32410);
  EXPECT_LE(rtpsDiscoveryPort(199), 65535);
}

TEST(Domain, PicksFromThePidInTheBenchRange) {
  for (int pid : {1, 99, 100, 12345, 4194303}) {
    const int d = pickDomainId(pid);
    EXPECT_GE(d, 100);
    EXPECT_LE(d, 129);  // below the integration tests' domains (base 130) and the unit DDS tests' 200..232
  }
}

TEST(Domain, SkipsADomainWhosePortIsTaken) {
  // Hold the discovery port of the domain the PID maps to; the pick moves on.
  const int pid = 4242;
  const int first = 100 + pid % 30;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(rtpsDiscoveryPort(first)));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    GTEST_SKIP() << "port already in use by someone else";
  }
  EXPECT_FALSE(domainLooksFree(first));
  EXPECT_NE(pickDomainId(pid), first);
  ::close(fd);
  EXPECT_TRUE(domainLooksFree(first));
}

TEST(Domain, SkipsADomainWhoseSharedMemoryDiscoveryPortIsLocked) {
  // The shm_only profile binds no socket: a domain in use shows as the shared lock every participant holds on
  // /dev/shm/fastrtps_port<7400 + 250 d>_sl. Hold one on the PID's domain; the pick moves on.
  const int pid = 4343;
  const int first = 100 + pid % 30;
  EXPECT_EQ(sharedMemoryDiscoveryPort(first), 7400 + 250 * first);
  const std::string lock = "/dev/shm/fastrtps_port" + std::to_string(sharedMemoryDiscoveryPort(first)) + "_sl";
  if (::access(lock.c_str(), F_OK) == 0) GTEST_SKIP() << lock << " exists (a participant of that domain here)";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_EXCL, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_SH), 0);
  EXPECT_FALSE(domainLooksFree(first));
  EXPECT_NE(pickDomainId(pid), first);
  ::close(fd);  // the participant is gone: a leftover file without a lock is a free domain
  EXPECT_TRUE(domainLooksFree(first));
  ::unlink(lock.c_str());
}
