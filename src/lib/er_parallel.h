/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_parallel.h - the library's one way of using threads: n jobs of the same
 * task, one POSIX thread each, the caller's thread taking job 0.  Jobs write
 * only their own results (no locks); a job whose thread cannot start runs
 * in the caller's thread after job 0's start, so the work is always done. */
#ifndef ER_PARALLEL_H
#define ER_PARALLEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The most jobs (threads) of one er_parallel call. */
#define ER_MAX_THREADS 16

/* Run fn(jobs + k * size) for k = 0 .. n - 1, concurrently; returns when
 * all are done.  n is clamped to 1 .. ER_MAX_THREADS: callers size their
 * jobs to the clamped count. */
void er_parallel(void *(*fn)(void *), void *jobs, size_t size, int n);

#ifdef __cplusplus
}
#endif

#endif
