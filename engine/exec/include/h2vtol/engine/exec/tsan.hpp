#pragma once
// TBB's synchronisation made visible to ThreadSanitizer. Debian's libtbb is not built with TSan,
// so the happens-before edges of its scheduler (a task body's writes are visible to the thread
// that waits for the parallel algorithm to return) are invisible to it, and every object a worker
// touched and the calling thread frees afterwards is reported as a race (helper measurement,
// issue 11: 24-47 reports per run with Debian's libtbb, 0 with a TSan-built oneTBB 2021.8, the
// same binaries). A task body begins with acquire() and ends with release(); the calling thread
// calls release() before the parallel algorithm and acquire() after it. Concurrent task bodies
// stay unordered (a body acquires only what finished bodies released), so a race between two of
// them is still reported. No-ops in every other build.
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace h2vtol::tsan {

#if defined(__SANITIZE_THREAD__)
inline char sync_object;
inline void acquire() { __tsan_acquire(&sync_object); }
inline void release() { __tsan_release(&sync_object); }
#else
inline void acquire() {}
inline void release() {}
#endif

}  // namespace h2vtol::tsan
