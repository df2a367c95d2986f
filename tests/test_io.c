/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_io - text formats: matches and matrices, plain and bracket forms,
 * comments, and bad lines (the error names the file and the line). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "er_io.h"

static char dir[256];

static const char *put(const char *name, const char *text)
{
    static char p[512];
    FILE *f;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    f = fopen(p, "w");
    fputs(text, f);
    fclose(f);
    return p;
}

static void bad_matrix(const char *text, int rows, int cols, const char *part)
{
    double M[12];
    er_error err;
    er_error_clear(&err);
    check(er_matrix_parse(M, rows, cols, text, "m.txt", &err) != ER_OK,
          "'%s' must fail", text);
    check(strstr(err.msg, part) != NULL, "'%s': message '%s' lacks '%s'", text,
          err.msg, part);
}

int main(void)
{
    er_error err;
    /* a message is one line, whatever its parts hold */
    er_fail(&err, ER_ERR, "OpenCV: %s", "(-215) assertion failed\nin function f\n\n");
    check(strcmp(err.msg, "OpenCV: (-215) assertion failed in function f") == 0, "'%s'",
          err.msg);
    double M[12], B[9];
    er_match *m = NULL;
    int *lines = NULL, n = 0, i;
    const char *p;
    if (check_tmpdir(dir, sizeof dir, "test_io") != 0)
        return 1;

    /* matches: comments, blank lines, line numbers */
    p = put("m.txt", "# header\n1 2 3 4\n\n  5.5 -6e1 7 8 # trailing\n9,10 11 12\n");
    check(er_matches_read(&m, &lines, &n, p, &err) == ER_OK, "read: %s", err.msg);
    check(n == 3, "n = %d", n);
    if (n == 3) {
        check(m[1].x0 == 5.5 && m[1].y0 == -60 && m[1].x1 == 7 && m[1].y1 == 8,
              "values");
        check(lines[0] == 2 && lines[1] == 4 && lines[2] == 5, "line numbers");
    }
    free(m);
    free(lines);
    p = put("bad1.txt", "1 2 3 4\n1 2 3\n");
    check(er_matches_read(&m, NULL, &n, p, &err) != ER_OK &&
          strstr(err.msg, "bad1.txt:2:"), "too few: %s", err.msg);
    p = put("bad2.txt", "1 2 3 4\n\n1 2 3 4 5\n");
    check(er_matches_read(&m, NULL, &n, p, &err) != ER_OK &&
          strstr(err.msg, "bad2.txt:3:"), "too many: %s", err.msg);
    p = put("bad3.txt", "1 2 nan 4\n");
    check(er_matches_read(&m, NULL, &n, p, &err) != ER_OK &&
          strstr(err.msg, ":1:") && strstr(err.msg, "non-finite"), "nan: %s", err.msg);
    p = put("bad4.txt", "1 2 3 4x\n");
    check(er_matches_read(&m, NULL, &n, p, &err) != ER_OK &&
          strstr(err.msg, "not a number"), "garbage: %s", err.msg);
    p = put("bad5.txt", "1 2 inf 4\n");
    check(er_matches_read(&m, NULL, &n, p, &err) != ER_OK, "inf: %s", err.msg);
    check(er_matches_read(&m, NULL, &n, "/nonexistent/x.txt", &err) == ER_ERR_IO &&
          strstr(err.msg, "cannot open"), "missing: %s", err.msg);
    p = put("empty.txt", "# nothing\n");
    check(er_matches_read(&m, NULL, &n, p, &err) == ER_OK && n == 0, "empty file");
    free(m);

    /* matrices */
    check(er_matrix_parse(M, 3, 3, "1 2 3\n4 5 6\n7 8 9\n", "a", &err) == ER_OK &&
          M[0] == 1 && M[4] == 5 && M[8] == 9, "plain 3x3");
    check(er_matrix_parse(B, 3, 3, "[1 2 3; 4 5 6; 7 8 9]", "b", &err) == ER_OK &&
          memcmp(M, B, sizeof B) == 0, "bracket form: %s", err.msg);
    check(er_matrix_parse(B, 3, 3, "# F\n[1, 2, 3;\n 4, 5, 6;\n 7, 8, 9]\n", "c", &err)
          == ER_OK && memcmp(M, B, sizeof B) == 0, "bracket over lines: %s", err.msg);
    check(er_matrix_parse(B, 3, 3, "[1 2 3\n4 5 6\n7 8 9]", "d", &err) == ER_OK &&
          memcmp(M, B, sizeof B) == 0, "bracket with newlines: %s", err.msg);
    check(er_matrix_parse(M, 3, 4, "1 0 0 5 # P\n0 1 0 6\n0 0 1 7\n", "e", &err) == ER_OK
          && M[3] == 5 && M[11] == 7, "3x4");
    bad_matrix("1 2 3\n4 5 6\n", 3, 3, "found 2 rows");
    bad_matrix("1 2 3\n4 5\n7 8 9\n", 3, 3, "m.txt:2:");
    bad_matrix("1 2 3\n4 5 6\n7 8 9\n1 2 3\n", 3, 3, "m.txt:4:");
    bad_matrix("1 2 3\n4 5 6 7\n7 8 9\n", 3, 3, "m.txt:2:");
    bad_matrix("1 2 3\n4 nan 6\n7 8 9\n", 3, 3, "non-finite");
    bad_matrix("[1 2 3; 4 5 6; 7 8 9", 3, 3, "missing ']'");
    bad_matrix("[1 2 3; 4 5 6; 7 8 9] 4", 3, 3, "text after");
    bad_matrix("1 2 3\n4 x 6\n7 8 9\n", 3, 3, "m.txt:2: not a number");
    bad_matrix("1 0 0\n0 1 0\n0 0 1\n", 3, 4, "m.txt:1:");

    /* write then read back exactly; unwritable path leaves nothing */
    for (i = 0; i < 9; i++)
        M[i] = 1.0 / (i + 3.0) - 0.1 * i;
    {
        char path[512];
        snprintf(path, sizeof path, "%s/H.txt", dir);
        check(er_matrix_write(path, M, 3, 3, &err) == ER_OK, "write");
        check(er_matrix_read(B, 3, 3, path, &err) == ER_OK &&
              memcmp(M, B, sizeof B) == 0, "exact round trip");
    }
    check(er_matrix_write("/nonexistent/H.txt", M, 3, 3, &err) == ER_ERR_IO,
          "unwritable");
    M[4] = 0.0 / 0.0;
    {
        char path[512];
        snprintf(path, sizeof path, "%s/N.txt", dir);
        check(er_matrix_write(path, M, 3, 3, &err) != ER_OK &&
              access(path, F_OK) != 0, "non-finite matrix not written");
    }
    return check_report("test_io");
}
