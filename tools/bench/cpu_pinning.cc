#include "tools/bench/cpu_pinning.h"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace neurodmc::bench {

BenchCpus PinForBench() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  std::vector<int> ids;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
    for (int i = 0; i < CPU_SETSIZE; ++i) {
      if (CPU_ISSET(i, &allowed)) ids.push_back(i);
    }
  }
  if (ids.size() < 2) return {};
  cpu_set_t mine;
  CPU_ZERO(&mine);
  CPU_SET(ids[0], &mine);
  if (sched_setaffinity(0, sizeof mine, &mine) != 0) {
    throw std::runtime_error(std::string("cannot pin to a CPU: ") + std::strerror(errno));
  }
  return {ids[0], ids[1]};
}

}  // namespace neurodmc::bench
