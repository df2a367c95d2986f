/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_cli - option parsing from the declaration: defaults, ranges, choices,
 * two-valued options, flags, "--name=value", "--", positional counts. */
#include <string.h>

#include "check.h"
#include "er_cli.h"

static double d;
static int i, f, sz[2];
static const char *ch, *st;
static const er_opt opts[] = {
    {"num", ER_OPT_DOUBLE, &d, "0.5", 0, 1, NULL, "X", "a number in [0, 1]", 0},
    {"count", ER_OPT_INT, &i, "3", 1, 10, NULL, "N", "an integer in [1, 10]", 0},
    {"flag", ER_OPT_FLAG, &f, NULL, 0, 0, NULL, NULL, "a flag", 0},
    {"mode", ER_OPT_CHOICE, &ch, "a", 0, 0, "a|bb|c", NULL, "a choice", 0},
    {"size", ER_OPT_INT2, sz, "0 0", 0, 100, NULL, "W H", "two integers", 0},
    {"name", ER_OPT_STRING, &st, NULL, 0, 0, NULL, "S", "a string", 0},
};
static const er_cli cli = {"prog", "in out", "test", NULL, opts, 6, 2, 2, NULL, NULL};

static int parse(const char *line, char **pos, int *npos, er_error *err)
{
    static char buf[512];
    char *argv[32];
    int argc = 0;
    char *t;
    strcpy(buf, line);
    for (t = strtok(buf, " "); t; t = strtok(NULL, " "))
        argv[argc++] = t;
    er_error_clear(err);
    return er_cli_parse(&cli, argc, argv, pos, npos, err);
}

int main(void)
{
    char *pos[32];
    int n;
    er_error err;
    check(parse("prog a b", pos, &n, &err) == ER_OK && n == 2, "two files");
    check(d == 0.5 && i == 3 && f == 0 && strcmp(ch, "a") == 0 && sz[0] == 0 && st == NULL,
          "defaults");
    check(parse("prog --num 0.25 a --count=7 --flag b --mode bb --size 4 5 --name x", pos, &n,
                &err) == ER_OK, "options anywhere: %s", err.msg);
    check(d == 0.25 && i == 7 && f == 1 && strcmp(ch, "bb") == 0 && sz[0] == 4 && sz[1] == 5 &&
          strcmp(st, "x") == 0 && n == 2 && strcmp(pos[0], "a") == 0 && strcmp(pos[1], "b") == 0,
          "values");
    check(parse("prog a b -- ", pos, &n, &err) == ER_OK, "--");
    check(parse("prog --num 2 a b", pos, &n, &err) != ER_OK && strstr(err.msg, "out of range"),
          "range: %s", err.msg);
    check(parse("prog --num x a b", pos, &n, &err) != ER_OK && strstr(err.msg, "not a number"),
          "number: %s", err.msg);
    check(parse("prog --num nan a b", pos, &n, &err) != ER_OK, "nan refused");
    check(parse("prog --count 2.5 a b", pos, &n, &err) != ER_OK &&
          strstr(err.msg, "not an integer"), "integer: %s", err.msg);
    check(parse("prog --mode d a b", pos, &n, &err) != ER_OK && strstr(err.msg, "a|bb|c"),
          "choice: %s", err.msg);
    check(parse("prog --mode b a b", pos, &n, &err) != ER_OK, "no prefix match of choices");
    check(parse("prog --size 4 a b", pos, &n, &err) != ER_OK, "two values needed");
    check(parse("prog --bogus a b", pos, &n, &err) != ER_OK && strstr(err.msg, "unknown"),
          "unknown: %s", err.msg);
    check(parse("prog -x a b", pos, &n, &err) != ER_OK, "short options refused");
    check(parse("prog a", pos, &n, &err) != ER_OK && strstr(err.msg, "expected 2"),
          "count: %s", err.msg);
    check(parse("prog a b c", pos, &n, &err) != ER_OK, "too many files");
    check(parse("prog --flag=1 a b", pos, &n, &err) != ER_OK, "flag takes no value");
    check(parse("prog --num", pos, &n, &err) != ER_OK && strstr(err.msg, "needs a value"),
          "missing value: %s", err.msg);
    check(parse("prog --help", pos, &n, &err) == 1, "help");
    return check_report("test_cli");
}
