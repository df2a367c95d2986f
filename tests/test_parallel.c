/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_parallel - er_parallel runs every job once, each on its own slice,
 * for 1 to ER_MAX_THREADS jobs; more are clamped to ER_MAX_THREADS. */
#include "check.h"
#include "er_parallel.h"

typedef struct {
    int t, T, runs;
    long sum;
} job;

static void *work(void *arg)
{
    job *j = arg;
    long i;
    for (i = j->t; i < 100000; i += j->T)
        j->sum += i;
    j->runs++;
    return 0;
}

int main(void)
{
    int n, t;
    for (n = 1; n <= ER_MAX_THREADS + 3; n++) {
        job jobs[ER_MAX_THREADS + 3];
        int m = n > ER_MAX_THREADS ? ER_MAX_THREADS : n, once = 1;
        long total = 0;
        for (t = 0; t < n; t++) {
            jobs[t].t = t;
            jobs[t].T = m;
            jobs[t].runs = 0;
            jobs[t].sum = 0;
        }
        er_parallel(work, jobs, sizeof *jobs, n);
        for (t = 0; t < m; t++) {
            total += jobs[t].sum;
            once = once && jobs[t].runs == 1;
        }
        for (t = m; t < n; t++)
            once = once && jobs[t].runs == 0;
        check(once && total == 99999L * 100000 / 2, "%d jobs: each once, sum %ld", n, total);
    }
    return check_report("test_parallel");
}
