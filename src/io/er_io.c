/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_io.c - see er_io.h */
#define _POSIX_C_SOURCE 200809L
#include "er_io.h"
#include "er_outputs.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

FILE *er_atomic_open(er_atomic *a, const char *path, er_error *err)
{
    size_t len = strlen(path);
    int fd;
    a->f = NULL;
    a->tmp = malloc(len + 16);
    a->path = malloc(len + 1);
    if (!a->tmp || !a->path) {
        free(a->tmp);
        free(a->path);
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        return NULL;
    }
    memcpy(a->path, path, len + 1);
    er_temp_name(a->tmp, len + 16, path);
    fd = er_cleanup_mkstemp(a->tmp);
    if (fd < 0) {
        er_fail(err, ER_ERR_IO, "cannot write %s: %s", path, strerror(errno));
        free(a->tmp);
        free(a->path);
        return NULL;
    }
    fchmod(fd, er_output_mode(path));
    a->f = fdopen(fd, "wb");
    if (!a->f) {
        er_fail(err, ER_ERR_IO, "cannot write %s: %s", path, strerror(errno));
        close(fd);
        unlink(a->tmp);
        er_cleanup_remove(a->tmp);
        free(a->tmp);
        free(a->path);
        return NULL;
    }
    return a->f;
}

static void atomic_free(er_atomic *a)
{
    if (a->tmp)
        er_cleanup_remove(a->tmp);
    free(a->tmp);
    free(a->path);
    a->tmp = a->path = NULL;
    a->f = NULL;
}

int er_atomic_commit(er_atomic *a, er_error *err)
{
    int bad = ferror(a->f);
    if (fclose(a->f) != 0)
        bad = 1;
    if (bad || rename(a->tmp, a->path) != 0) { /* errno: fclose's or rename's */
        er_fail(err, ER_ERR_IO, "cannot write %s: %s", a->path, strerror(errno));
        unlink(a->tmp);
        atomic_free(a);
        return ER_ERR_IO;
    }
    atomic_free(a);
    return ER_OK;
}

void er_atomic_abort(er_atomic *a)
{
    if (a->f) {
        fclose(a->f);
        unlink(a->tmp);
    }
    atomic_free(a);
}

FILE *er_open_regular(const char *path, er_error *err)
{
    struct stat st;
    FILE *f;
    /* O_NONBLOCK: opening a FIFO for reading waits for a writer, forever;
     * the type is then checked on the opened descriptor (no race) */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY), fl;
    if (fd < 0) {
        er_fail(err, ER_ERR_IO, "cannot open %s: %s", path, strerror(errno));
        return NULL;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        er_fail(err, ER_ERR, "%s: not a regular file", path);
        return NULL;
    }
    fl = fcntl(fd, F_GETFL);
    if (fl == -1 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) == -1 || !(f = fdopen(fd, "rb"))) {
        er_fail(err, ER_ERR_IO, "cannot open %s: %s", path, strerror(errno));
        close(fd);
        return NULL;
    }
    return f;
}

char *er_read_file(const char *path, size_t *len, er_error *err)
{
    FILE *f = er_open_regular(path, err);
    char *buf = NULL;
    size_t cap = 0, n = 0;
    struct stat st;
    if (!f)
        return NULL;
    if (fstat(fileno(f), &st) != 0) {
        fclose(f);
        er_fail(err, ER_ERR_IO, "cannot read %s: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got;
        if (st.st_size > ER_TEXT_MAX_BYTES || n > (size_t)ER_TEXT_MAX_BYTES) {
            free(buf); /* (a file that grows while it is read, too) */
            fclose(f);
            er_fail(err, ER_ERR, "%s: larger than %ld MB, more than any text input of these "
                    "programs", path, ER_TEXT_MAX_BYTES >> 20);
            return NULL;
        }
        if (n + 4096 + 1 > cap) {
            size_t ncap = cap ? 2 * cap : 8192;
            char *nb = realloc(buf, ncap);
            if (!nb) {
                free(buf);
                fclose(f);
                er_fail(err, ER_ERR_ALLOC, "out of memory reading %s", path);
                return NULL;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, 4096, f);
        n += got;
        if (got < 4096)
            break;
    }
    if (ferror(f)) {
        free(buf);
        fclose(f);
        er_fail(err, ER_ERR_IO, "cannot read %s", path);
        return NULL;
    }
    fclose(f);
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        er_fail(err, ER_ERR, "%s: not a text file", path);
        return NULL;
    }
    if (len)
        *len = n;
    return buf;
}

/* Parse up to max numbers from s (already stripped of comments and brackets);
 * returns the count, or -1 on a token that is not a number, -2 on a
 * non-finite one, -3 on more than max numbers. */
static int parse_numbers(double *v, int max, char *s)
{
    int k = 0;
    char *p = s;
    for (;;) {
        char *end;
        double x;
        while (isspace((unsigned char)*p) || *p == ',')
            p++;
        if (*p == '\0')
            return k;
        errno = 0;
        x = strtod(p, &end);
        if (end == p || (*end && !isspace((unsigned char)*end) && *end != ','))
            return -1;
        if (!isfinite(x))
            return -2;
        if (k == max)
            return -3;
        v[k++] = x;
        p = end;
    }
}

char *er_text_next_line(char **rest, int *ln)
{
    char *line = *rest, *nl;
    if (!line || !*line)
        return NULL;
    nl = strchr(line, '\n');
    if (nl)
        *nl++ = '\0';
    *rest = nl;
    (*ln)++;
    return line;
}

/* Remove a '#' comment in place. */
static void strip_comment(char *line)
{
    char *h = strchr(line, '#');
    if (h)
        *h = '\0';
}

static const char *number_problem(int r)
{
    return r == -2 ? "non-finite number" : r == -3 ? "too many numbers"
                                                   : "not a number";
}

/* Rows of k numbers (the format named 'what' in the messages) into a new
 * array of n k doubles, with the line number of each row. */
static int read_rows(double **rows, int **lines, int *n, int k, const char *what,
                     const char *path, er_error *err)
{
    size_t len;
    char *buf = er_read_file(path, &len, err), *line, *rest = buf;
    double *out = NULL;
    int *lno = NULL;
    int cap = 0, cnt = 0, ln = 0;
    if (!buf)
        return err ? err->code : ER_ERR_IO;
    while ((line = er_text_next_line(&rest, &ln)) != NULL) {
        double v[4];
        int r;
        strip_comment(line);
        r = parse_numbers(v, k, line);
        if (r == 0)
            continue;
        if (r != k) {
            er_fail(err, ER_ERR, "%s:%d: expected %d numbers \"%s\" (%s)", path, ln, k, what,
                    r < 0 ? number_problem(r) : "too few numbers");
            goto fail;
        }
        if (cnt == cap) {
            int ncap = cap ? 2 * cap : 256;
            double *nm = realloc(out, (size_t)ncap * k * sizeof *nm);
            int *nl = realloc(lno, (size_t)ncap * sizeof *nl);
            if (nm)
                out = nm;
            if (nl)
                lno = nl;
            if (!nm || !nl) {
                er_fail(err, ER_ERR_ALLOC, "out of memory reading %s", path);
                goto fail;
            }
            cap = ncap;
        }
        memcpy(out + (size_t)cnt * k, v, (size_t)k * sizeof *v);
        lno[cnt] = ln;
        cnt++;
    }
    free(buf);
    *rows = out;
    *n = cnt;
    if (lines)
        *lines = lno;
    else
        free(lno);
    return ER_OK;
fail:
    free(buf);
    free(out);
    free(lno);
    return err ? err->code : ER_ERR;
}

int er_matches_read(er_match **m, int **lines, int *n, const char *path,
                    er_error *err)
{
    double *rows = NULL;
    int r = read_rows(&rows, lines, n, 4, "x0 y0 x1 y1", path, err), i;
    *m = NULL;
    if (r != ER_OK)
        return r;
    /* an er_match is its 4 doubles: copied field by field, no layout assumed */
    *m = malloc((size_t)(*n ? *n : 1) * sizeof **m);
    if (!*m) {
        free(rows);
        if (lines) {
            free(*lines);
            *lines = NULL;
        }
        return er_fail(err, ER_ERR_ALLOC, "out of memory reading %s", path);
    }
    for (i = 0; i < *n; i++) {
        (*m)[i].x0 = rows[4 * i];
        (*m)[i].y0 = rows[4 * i + 1];
        (*m)[i].x1 = rows[4 * i + 2];
        (*m)[i].y1 = rows[4 * i + 3];
    }
    free(rows);
    return ER_OK;
}

int er_points_read(double **xy, int **lines, int *n, const char *path, er_error *err)
{
    return read_rows(xy, lines, n, 2, "x y", path, err);
}

int er_points_write(const char *path, const double *xy, int n, er_error *err)
{
    er_atomic a;
    FILE *f;
    int i;
    for (i = 0; i < 2 * n; i++)
        if (!isfinite(xy[i]))
            return er_fail(err, ER_ERR, "%s: refusing to write a non-finite point", path);
    f = er_atomic_open(&a, path, err);
    if (!f)
        return ER_ERR_IO;
    for (i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g\n", xy[2 * i], xy[2 * i + 1]);
    return er_atomic_commit(&a, err);
}

int er_matches_write(const char *path, const er_match *m, int n, er_error *err)
{
    er_atomic a;
    FILE *f = er_atomic_open(&a, path, err);
    int i;
    if (!f)
        return ER_ERR_IO;
    for (i = 0; i < n; i++)
        fprintf(f, "%.10g %.10g %.10g %.10g\n", m[i].x0, m[i].y0, m[i].x1,
                m[i].y1);
    return er_atomic_commit(&a, err);
}

int er_matrix_parse(double *M, int rows, int cols, const char *text,
                    const char *name, er_error *err)
{
    size_t len = strlen(text);
    char *buf = malloc(len + 1), *line, *rest = buf;
    int row = 0, ln = 0, open = 0, closed = 0;
    if (!buf)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    memcpy(buf, text, len + 1);
    while ((line = er_text_next_line(&rest, &ln)) != NULL) {
        char *seg, *p;
        strip_comment(line);
        for (p = line; *p; p++) {
            if (*p == '[') {
                if (open || row > 0) {
                    er_fail(err, ER_ERR, "%s:%d: unexpected '['", name, ln);
                    goto fail;
                }
                open = 1;
                *p = ' ';
            } else if (*p == ']') {
                if (!open || closed) {
                    er_fail(err, ER_ERR, "%s:%d: unexpected ']'", name, ln);
                    goto fail;
                }
                closed = 1;
                *p = ';';
            } else if (closed && !isspace((unsigned char)*p) && *p != ';') {
                er_fail(err, ER_ERR, "%s:%d: text after ']'", name, ln);
                goto fail;
            }
        }
        /* ';' separates rows; in the plain form each line is one row. */
        for (seg = line; seg; ) {
            char *semi = strchr(seg, ';');
            double v[16];
            int r;
            if (semi)
                *semi = '\0';
            r = parse_numbers(v, cols, seg);
            if (r < 0 && r != -3) {
                er_fail(err, ER_ERR, "%s:%d: %s", name, ln, number_problem(r));
                goto fail;
            }
            if (r != 0) {
                if (r != cols) {
                    er_fail(err, ER_ERR, "%s:%d: expected %d numbers per row",
                            name, ln, cols);
                    goto fail;
                }
                if (row == rows) {
                    er_fail(err, ER_ERR, "%s:%d: more than %d rows", name, ln,
                            rows);
                    goto fail;
                }
                memcpy(M + row * cols, v, (size_t)cols * sizeof(double));
                row++;
            }
            seg = semi ? semi + 1 : NULL;
        }
    }
    if (open && !closed) {
        er_fail(err, ER_ERR, "%s:%d: missing ']'", name, ln);
        goto fail;
    }
    if (row != rows) {
        er_fail(err, ER_ERR, "%s: expected a %dx%d matrix, found %d row%s", name,
                rows, cols, row, row == 1 ? "" : "s");
        goto fail;
    }
    free(buf);
    return ER_OK;
fail:
    free(buf);
    return ER_ERR;
}

int er_matrix_read(double *M, int rows, int cols, const char *path,
                   er_error *err)
{
    char *text = er_read_file(path, NULL, err);
    int r;
    if (!text)
        return err ? err->code : ER_ERR_IO;
    r = er_matrix_parse(M, rows, cols, text, path, err);
    free(text);
    return r;
}

int er_matrix_write(const char *path, const double *M, int rows, int cols,
                    er_error *err)
{
    er_atomic a;
    FILE *f;
    int i, j;
    for (i = 0; i < rows * cols; i++)
        if (!isfinite(M[i]))
            return er_fail(err, ER_ERR, "%s: refusing to write a non-finite matrix",
                           path);
    f = er_atomic_open(&a, path, err);
    if (!f)
        return ER_ERR_IO;
    for (i = 0; i < rows; i++)
        for (j = 0; j < cols; j++)
            fprintf(f, "%.17g%c", M[i * cols + j], j + 1 < cols ? ' ' : '\n');
    return er_atomic_commit(&a, err);
}



void er_lens_print(FILE *f, const er_lens *L)
{
    int i;
    if (L->kind == ER_LENS_OPENCV) {
        fprintf(f, "opencv %.17g %.17g %.17g %.17g %d", L->fx, L->fy, L->ocx, L->ocy, L->nk);
        for (i = 0; i < L->nk; i++)
            fprintf(f, " %.17g", L->k[i]);
    } else {
        fprintf(f, "division %.17g %.17g %.17g %.17g", L->lambda, L->cx, L->cy, L->r0);
    }
}

int er_lens_write(const char *path, const er_lens *L, er_error *err)
{
    er_atomic a;
    FILE *f;
    int k;
    for (k = 0; k < 2; k++)
        if (!(isfinite(L[k].lambda) && isfinite(L[k].cx) && isfinite(L[k].cy) && L[k].r0 > 0))
            return er_fail(err, ER_ERR, "%s: refusing to write a non-finite lens", path);
    f = er_atomic_open(&a, path, err);
    if (!f)
        return ER_ERR_IO;
    for (k = 0; k < 2; k++) {
        er_lens_print(f, &L[k]);
        fputc('\n', f);
    }
    return er_atomic_commit(&a, err);
}

/* "opencv fx fy cx cy n k1 ... kn" */
static int parse_opencv(er_lens *L, const char *line, er_error *err)
{
    double v[4 + ER_LENS_MAX_COEFFS], K[9] = {0};
    int n, i, used;
    const char *p = line;
    char extra;
    if (sscanf(p, " opencv %lf %lf %lf %lf %d%n", &v[0], &v[1], &v[2], &v[3], &n, &used) != 5)
        return er_fail(err, ER_ERR, "expected 'opencv fx fy cx cy n k1 ... kn'");
    p += used;
    if (n < 0 || n > ER_LENS_MAX_COEFFS)
        return er_fail(err, ER_ERR, "%d coefficients (4, 5, 8, 12 or 14)", n);
    for (i = 0; i < n; i++) {
        if (sscanf(p, " %lf%n", &v[4 + i], &used) != 1)
            return er_fail(err, ER_ERR, "%d coefficients announced, %d given", n, i);
        p += used;
    }
    if (sscanf(p, " %c", &extra) == 1)
        return er_fail(err, ER_ERR, "more than %d coefficients", n);
    K[0] = v[0];
    K[4] = v[1];
    K[2] = v[2];
    K[5] = v[3];
    K[8] = 1;
    return er_lens_opencv(L, K, v + 4, n, err);
}

int er_lens_parse(er_lens *L, const char *line, er_error *err)
{
    char word[16], extra;
    double v[4];
    if (sscanf(line, " %15s", word) == 1 && strcmp(word, "opencv") == 0)
        return parse_opencv(L, line, err);
    if (sscanf(line, " %15s %lf %lf %lf %lf %c", word, &v[0], &v[1], &v[2], &v[3],
               &extra) != 5 || strcmp(word, "division") != 0)
        return er_fail(err, ER_ERR, "expected 'division lambda cx cy r0' or 'opencv "
                       "fx fy cx cy n k1 ... kn'");
    if (!(isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]) && v[3] >= 1 &&
          isfinite(v[3]) && fabs(v[0]) < 10))
        return er_fail(err, ER_ERR, "lambda must be finite (|lambda| < 10), the centre "
                       "finite and r0 at least 1 px");
    {   /* the undistortion u = c + (x - c) / (1 + lambda r^2) has a pole where
         * 1 + lambda r^2 = 0: none may lie inside the image, whose corners are
         * at most |c| + 1/2 away from the centre c (the image centre) */
        const double rx = fabs(v[1]) + 0.5, ry = fabs(v[2]) + 0.5;
        if (!(1 + v[0] * (rx * rx + ry * ry) / (v[3] * v[3]) > 0))
            return er_fail(err, ER_ERR, "lambda %g puts a pole of the lens inside the image "
                           "(1 + lambda r^2 = 0 at r < %g px)", v[0], hypot(rx, ry));
    }
    memset(L, 0, sizeof *L);
    L->kind = ER_LENS_DIVISION;
    L->lambda = v[0];
    L->cx = v[1];
    L->cy = v[2];
    L->r0 = v[3];
    return ER_OK;
}

int er_lens_read(er_lens *L, const char *path, er_error *err)
{
    char *text = er_read_file(path, NULL, err), *rest, *line;
    int k = 0, ln = 0, r = ER_OK;
    if (!text)
        return err ? err->code : ER_ERR_IO;
    rest = text;
    while (r == ER_OK && (line = er_text_next_line(&rest, &ln)) != NULL) {
        char word[16];
        er_error e2;
        if (sscanf(line, " %15s", word) != 1 || word[0] == '#')
            continue;
        if (k == 2)
            r = er_fail(err, ER_ERR, "%s:%d: more than two lens lines (image 0, image 1)",
                        path, ln);
        else if (er_lens_parse(&L[k], line, &e2) != ER_OK)
            r = er_fail(err, ER_ERR, "%s:%d: %s (two lines, image 0 then image 1)", path, ln,
                        e2.msg);
        else
            k++;
    }
    if (r == ER_OK && k != 2)
        r = er_fail(err, ER_ERR, "%s: %d lens line(s), 2 expected (image 0, image 1)", path, k);
    free(text);
    return r;
}
