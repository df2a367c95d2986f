/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_parallel.c - see er_parallel.h */
#define _POSIX_C_SOURCE 200809L
#include "er_parallel.h"

#include <pthread.h>

void er_parallel(void *(*fn)(void *), void *jobs, size_t size, int n)
{
    pthread_t th[ER_MAX_THREADS];
    char *j = jobs;
    int t, started = 0;
    n = n < 1 ? 1 : n > ER_MAX_THREADS ? ER_MAX_THREADS : n;
    for (t = 1; t < n; t++) {
        if (pthread_create(&th[t], NULL, fn, j + size * t) != 0)
            break;
        started = t;
    }
    for (t = started + 1; t < n; t++)
        fn(j + size * t);
    fn(j);
    for (t = 1; t <= started; t++)
        pthread_join(th[t], NULL);
}
