#pragma once
// Thread CPU time, the bench programs' cost measure (robust to the other processes on a
// shared machine).
#include <ctime>

namespace mcdt::benchvision {

inline double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

}  // namespace mcdt::benchvision
