/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_error.h - error reporting of the library.
 *
 * The library never prints and never exits: a function that can fail returns
 * ER_OK (0) or a negative code, and writes a one-line message into the
 * er_error given by the caller (which may be NULL).  Only a program's main
 * prints "program: message" and chooses the exit status.
 */
#ifndef ER_ERROR_H
#define ER_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    ER_OK = 0,
    ER_ERR = -1,       /* generic failure (bad input, degenerate data, ...) */
    ER_ERR_ALLOC = -2, /* out of memory */
    ER_ERR_IO = -3,    /* file missing, unreadable or unwritable */
    ER_ERR_USAGE = -4  /* wrong command line (programs exit with status 2) */
};

typedef struct {
    int code;
    char msg[512];
} er_error;

/* Set code and message (printf format) as one line: line breaks become
 * spaces, trailing blanks are dropped (a library's text may end with a
 * newline); return code.  err may be NULL. */
int er_fail(er_error *err, int code, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clear an error. */
void er_error_clear(er_error *err);

/* Overflow-checked product a*b*c of sizes; 0 on overflow (or a zero factor). */
size_t er_size_mul3(size_t a, size_t b, size_t c);

#ifdef __cplusplus
}
#endif

#endif
