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
// 100 + pid % 100, moved forward (wrapping in 100..199) past domains that look in use.
int pickDomainId(int pid);

}  // namespace rotamag::bench
