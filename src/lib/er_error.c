/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_error.c - see er_error.h */
#include "er_error.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>

int er_fail(er_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        char *c, *end;
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        /* one line, whatever a library's text holds (OpenCV's exceptions end
         * with a newline): line breaks become spaces, trailing blanks go */
        for (c = end = err->msg; *c; c++) {
            if (*c == '\n' || *c == '\r')
                *c = ' ';
            if (*c != ' ' && *c != '\t')
                end = c + 1;
        }
        *end = '\0';
        err->code = code;
    }
    return code;
}

void er_error_clear(er_error *err)
{
    if (err) {
        err->code = ER_OK;
        err->msg[0] = '\0';
    }
}

size_t er_size_mul3(size_t a, size_t b, size_t c)
{
    if (a == 0 || b == 0 || c == 0)
        return 0;
    if (a > SIZE_MAX / b)
        return 0;
    if (a * b > SIZE_MAX / c)
        return 0;
    return a * b * c;
}
