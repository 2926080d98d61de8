#pragma once
// A fresh DDS domain for each bench run, so two benches (or a bench and a lab session on domain 0) never see
// each other's topics.
namespace rotamag::bench {

// First participant's metatraffic unicast port of a domain in the RTPS well-known port mapping
// (PB 7400 + DG 250 * domain + d1 10).
int rtpsDiscoveryPort(int domain);
// The shared-memory transport's discovery port of a domain (PB 7400 + DG 250 * domain + d0 0): the shm_only
// profile discovers over /dev/shm/fastrtps_port<this> only (it binds no socket), and every participant of the domain holds a shared
// flock on its "_sl" file while it lives (how Fast DDS itself tells a live port from a dead one).
int sharedMemoryDiscoveryPort(int domain);
// True if no process on this host uses the domain: nobody holds its UDP discovery port on 127.0.0.1 (the UDP
// profiles) and nobody holds the lock of its shared-memory discovery port (the shm_only profile).
bool domainLooksFree(int domain);
// The bench's domains, 100..129: below the integration tests' (ROTAMAG_INTEGRATION_DOMAIN_BASE 130 + one per test
// case, to ~192) and the unit DDS tests' 200..232, so a test started after the bench picked its domain cannot
// land on it (the in-use check below only sees domains already in use), and above the lab's and the README's
// hand-run domains (0, 3, 7, 8).
constexpr int kBenchDomainFirst = 100;
constexpr int kBenchDomainCount = 30;
// 100 + pid % 30, moved forward (wrapping in 100..129) past domains that look in use.
int pickDomainId(int pid);

}  // namespace rotamag::bench
