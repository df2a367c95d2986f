/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_cli - the option parser on any command line (the input split at
 * newlines into arguments): a parse or one error, values within their
 * declared ranges. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    double d;
    int i, f, sz[2], npos, k, argc = 1;
    const char *ch = NULL, *st = NULL;
    const er_opt opts[] = {
        {"num", ER_OPT_DOUBLE, &d, "0.5", 0, 1, NULL, "X", "a number", 0},
        {"count", ER_OPT_INT, &i, "3", 1, 10, NULL, "N", "an integer", 0},
        {"flag", ER_OPT_FLAG, &f, NULL, 0, 0, NULL, NULL, "a flag", 0},
        {"mode", ER_OPT_CHOICE, &ch, "a", 0, 0, "a|bb|c", NULL, "a choice", 0},
        {"size", ER_OPT_INT2, sz, "0 0", 0, 100, NULL, "W H", "two integers", 0},
        {"name", ER_OPT_STRING, &st, NULL, 0, 0, NULL, "S", "a string", 'o'},
    };
    const er_cli cli = {"prog", "in out", "fuzz", NULL, opts, 6, 0, 3, "io-"};
    char *buf = malloc(size + 1), *argv[256], *pos[256], *s;
    er_error err;
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = 0;
    argv[0] = "prog";
    for (s = buf; argc < 255; argc++) {
        char *e = strchr(s, '\n');
        argv[argc] = s;
        if (!e) {
            argc++;
            break;
        }
        *e = 0;
        s = e + 1;
    }
    argv[argc] = NULL;
    if (er_cli_parse(&cli, argc, argv, pos, &npos, &err) == ER_OK) {
        if (!(d >= 0 && d <= 1) || i < 1 || i > 10 || sz[0] < 0 || sz[1] > 100 || npos > 3)
            abort();
        for (k = 0; k < npos; k++)
            if (!pos[k])
                abort();
    }
    free(buf);
    return 0;
}
