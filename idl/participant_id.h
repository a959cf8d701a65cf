#pragma once

#include <string>

namespace neurodmc::dds {

/// A participant id for a new participant on @p domain_id whose ports no other participant
/// has left in shared memory, or -1 (Fast DDS's automatic choice) when every id has.
///
/// Why: Fast DDS 2.9 gives a new participant the lowest free id, and so a process restarted
/// after kill -9 takes the dead one's id and, with it, its ports. Its peers still hold the
/// dead one's shared-memory port open until its discovery lease ends and keep writing into
/// that: the restarted process hears nothing (a restarted monitor recorded nothing in 2 of 5
/// tries). A participant that ends cleanly removes its port files; a killed one leaves them,
/// "<shm_dir>/fastrtps_port<N>", N its metatraffic or user unicast port. So the id starts
/// from the PID and skips every id one of whose two port files exists (held by a live
/// participant, or left by a dead one). Successive calls in one process give successive ids.
/// Ports follow the RTPS defaults (7400 + 250 · domain + 10 or 11 + 2 · id), and ids stay
/// below the next domain's ports and below port 65536.
int FreshParticipantId(int domain_id, const std::string& shm_dir = "/dev/shm");

/// The same for a given starting point (@p start, e.g. a PID): for the tests.
int FreshParticipantId(int domain_id, const std::string& shm_dir, long start);

}  // namespace neurodmc::dds
