// Give the heap's free pages back to the system (glibc's malloc_trim; elsewhere nothing).
//
// A long test writes a checkpoint now and then; each is larger than the last (the history grows),
// so its buffers never fit the holes the last one left, and glibc keeps the heap they grew: the
// process's memory rose by about 0.7 MB per checkpoint (bench/RESULTS.md, "Long runs"). The test
// calls this after each checkpoint, once the writer's and the caller's buffers are freed.
#pragma once

#include <cstdlib>  // first: on glibc it defines __GLIBC__, which the test below reads

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gbm {

inline void release_free_heap() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace gbm
