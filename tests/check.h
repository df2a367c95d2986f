/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* check.h - a tiny test harness: check(cond, fmt, ...) prints file:line and
 * the message when cond is false, and counts.  check_report() prints the
 * summary line read by run_tests.py and returns the exit status. */
#ifndef CHECK_H
#define CHECK_H

#include <stdio.h>

static int check_run_, check_fail_;

#define check(cond, ...)                                                     \
    do {                                                                     \
        check_run_++;                                                        \
        if (!(cond)) {                                                       \
            check_fail_++;                                                   \
            printf("%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);  \
            printf(__VA_ARGS__);                                             \
            printf("\n");                                                    \
        }                                                                    \
    } while (0)

/* A new directory dir/<name>_XXXXXX under $TMPDIR (the test runner's own
 * temporary folder, removed after the suite) or /tmp; 0 on success. */
#include <stdlib.h>
char *mkdtemp(char *);
static inline int check_tmpdir(char *dir, size_t n, const char *name)
{
    const char *t = getenv("TMPDIR");
    snprintf(dir, n, "%s/%s_XXXXXX", t && *t ? t : "/tmp", name);
    return mkdtemp(dir) ? 0 : -1;
}

static int check_report(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, check_run_, check_fail_);
    return check_fail_ ? 1 : 0;
}

#endif
