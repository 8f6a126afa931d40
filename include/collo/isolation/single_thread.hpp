// SPDX-License-Identifier: MIT
#pragma once
// Whether this process may fork a child that goes on to run arbitrary code (a solve).
//
// A child forked from a process with several threads holds a copy of every lock those threads
// held at the fork (the allocator's, stdio's, a solver's), with nobody left to release them;
// POSIX allows such a child only async-signal-safe calls until it execs. Built with
// AddressSanitizer, a child of a two-thread process deadlocked in operator new[] (inside
// Ipopt::TNLPAdapter::GetSpaces) at 0 % CPU. So collo forks only from a single-threaded process
// and refuses otherwise (collo::Error naming the fix).
//
// WARNINGS
// 1. The threads are counted as the entries of /proc/self/task (Linux). Where that cannot be
//    read (other systems, no /proc), the count is unknown and the fork is allowed: there the
//    caller must make sure the process has one thread.
// 2. A thread that was just joined can stay listed for a moment (the kernel removes its entry
//    after it wakes the joiner), so a count above one is taken again for up to 200 ms before
//    it is believed.

#include <chrono>
#include <cstring>
#include <source_location>
#include <string>
#include <thread>

#include "collo/error.hpp"

#if defined(__linux__)
#include <dirent.h>
#endif

namespace collo {

/// The threads of this process, from /proc/self/task; -1 if that cannot be read.
inline int process_thread_count() {
#if defined(__linux__)
  DIR* dir = ::opendir("/proc/self/task");
  if (dir == nullptr) return -1;
  int count = 0;
  while (const dirent* entry = ::readdir(dir))
    if (entry->d_name[0] != '.') ++count;
  ::closedir(dir);
  return count;
#else
  return -1;
#endif
}

/// Throws collo::Error (at `where`) unless this process has a single thread or the count is
/// unknown (see the file comment). `what` names the caller ("collo::run_isolated").
inline void require_single_thread(const char* what,
                                  std::source_location where = std::source_location::current()) {
  int threads = process_thread_count();
  for (int attempt = 0; threads > 1 && attempt < 200; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    threads = process_thread_count();
  }
  COLLO_CHECK_AT(where, threads <= 1,
                 what << " forks, but this process has " << threads
                      << " threads (expected 1: a child forked beside other threads can deadlock "
                         "on a lock one of them held). Call it from the only thread, before "
                         "starting threads or after joining them; for several solves at once use "
                         "collo::run_isolated's `parallel`, not one thread per solve");
}

}  // namespace collo
