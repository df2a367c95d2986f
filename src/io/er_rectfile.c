/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectfile.c - see er_rectfile.h */
#include "er_rectfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_io.h"
#include "er_linalg.h"

/* The keys of version 1, in the order they are written. */
enum { K_VERSION, K_METHOD, K_FRAMING, K_F, K_SIZE0, K_LENS0, K_H0, K_CANVAS0, K_SIZE1,
       K_LENS1, K_H1, K_CANVAS1, K_COUNT };
static const char *const KEYS[K_COUNT] = {
    "rectification", "method", "framing", "F", "image0_size", "image0_lens", "image0_H",
    "image0_canvas", "image1_size", "image1_lens", "image1_H", "image1_canvas"};

static void print_numbers(FILE *f, const char *key, const double *v, int n)
{
    int i;
    fprintf(f, "%s=", key);
    for (i = 0; i < n; i++)
        fprintf(f, "%.17g%c", v[i], i + 1 < n ? ' ' : '\n');
}

int er_rectfile_write(const char *path, const er_rectification *r, er_error *err)
{
    er_atomic a;
    FILE *f;
    int k;
    er_error e2;
    if (er_rectification_check(r, &e2) != ER_OK)
        return er_fail(err, ER_ERR, "%s: refusing to write the rectification: %s", path,
                       e2.msg);
    if (!(f = er_atomic_open(&a, path, err)))
        return ER_ERR_IO;
    fprintf(f, "# epirect rectification file (format: src/io/er_rectfile.h)\n"
               "# x1^T F x0 = 0; image k's H maps its undistorted pixels to its canvas\n");
    fprintf(f, "rectification=%d\nmethod=%s\nframing=%s\n", ER_RECTIFICATION_VERSION,
            r->method, r->framing);
    print_numbers(f, "F", r->F, 9);
    for (k = 0; k < 2; k++) {
        fprintf(f, "image%d_size=%d %d\nimage%d_lens=", k, r->size[k][0], r->size[k][1], k);
        if (er_lens_is_pinhole(&r->lens[k]))
            fputs("pinhole", f);
        else
            er_lens_print(f, &r->lens[k]);
        fputc('\n', f);
        if (r->has_H)
            print_numbers(f, KEYS[k ? K_H1 : K_H0], r->H[k], 9);
        else
            fprintf(f, "image%d_H=none\n", k);
        fprintf(f, "image%d_canvas=%d %d\n", k, r->canvas[k][0], r->canvas[k][1]);
    }
    return er_atomic_commit(&a, err);
}

/* Exactly n finite numbers in s. */
static int numbers(double *v, int n, const char *s)
{
    int i, used;
    char extra;
    for (i = 0; i < n; i++) {
        if (sscanf(s, " %lf%n", &v[i], &used) != 1 || !isfinite(v[i]))
            return 0;
        s += used;
    }
    return sscanf(s, " %c", &extra) != 1;
}

/* Exactly two integers. */
static int two_ints(int *v, const char *s)
{
    double d[2];
    if (!numbers(d, 2, s) || d[0] != floor(d[0]) || d[1] != floor(d[1]) ||
        fabs(d[0]) > 1e9 || fabs(d[1]) > 1e9)
        return 0;
    v[0] = (int)d[0];
    v[1] = (int)d[1];
    return 1;
}

/* One word of at most ER_RECTIFICATION_NAME - 1 characters. */
static int word(char *dst, const char *s)
{
    char w[ER_RECTIFICATION_NAME + 1], extra;
    if (sscanf(s, " %32s %c", w, &extra) != 1 || strlen(w) >= ER_RECTIFICATION_NAME)
        return 0;
    memcpy(dst, w, strlen(w) + 1);
    return 1;
}

static int parse_value(er_rectification *r, int key, const char *v, int *pinhole, int *noH,
                       int *version, er_error *err)
{
    int k = key >= K_SIZE1;
    double d;
    switch (key) {
    case K_VERSION:
        if (!numbers(&d, 1, v) || d != floor(d))
            return er_fail(err, ER_ERR, "the version is not a number");
        *version = (int)d;
        if (*version != ER_RECTIFICATION_VERSION)
            return er_fail(err, ER_ERR, "version %g of the rectification file (this build "
                           "reads version %d)", d, ER_RECTIFICATION_VERSION);
        return ER_OK;
    case K_METHOD:
        return word(r->method, v) ? ER_OK : er_fail(err, ER_ERR, "method: one word expected");
    case K_FRAMING:
        if (!word(r->framing, v) || (er_frame_parse(r->framing) < 0 &&
                                     strcmp(r->framing, "polar") != 0 &&
                                     strcmp(r->framing, "raw") != 0))
            return er_fail(err, ER_ERR, "framing: full, valid, input, raw or polar expected");
        return ER_OK;
    case K_F:
        return numbers(r->F, 9, v) ? ER_OK
               : er_fail(err, ER_ERR, "F: 9 finite numbers expected");
    case K_SIZE0: case K_SIZE1:
        return two_ints(r->size[k], v) ? ER_OK
               : er_fail(err, ER_ERR, "%s: two integers expected", KEYS[key]);
    case K_CANVAS0: case K_CANVAS1:
        return two_ints(r->canvas[k], v) ? ER_OK
               : er_fail(err, ER_ERR, "%s: two integers expected", KEYS[key]);
    case K_LENS0: case K_LENS1: {
        char w[16];
        if (sscanf(v, " %15s", w) == 1 && strcmp(w, "pinhole") == 0) {
            char extra;
            pinhole[k] = 1;
            return sscanf(v, " pinhole %c", &extra) != 1 ? ER_OK
                   : er_fail(err, ER_ERR, "%s: nothing may follow 'pinhole'", KEYS[key]);
        }
        if (er_lens_parse(&r->lens[k], v, err) != ER_OK) {
            char msg[sizeof err->msg];
            memcpy(msg, err->msg, sizeof msg);
            return er_fail(err, ER_ERR, "%s: %.400s, or 'pinhole'", KEYS[key], msg);
        }
        return ER_OK;
    }
    case K_H0: case K_H1: {
        char w[8], extra;
        if (sscanf(v, " %7s %c", w, &extra) == 1 && strcmp(w, "none") == 0) {
            noH[k] = 1;
            return ER_OK;
        }
        return numbers(r->H[k], 9, v) ? ER_OK
               : er_fail(err, ER_ERR, "%s: 9 finite numbers or 'none' expected", KEYS[key]);
    }
    }
    return ER_ERR;
}

int er_rectfile_is(const char *text)
{
    const char *p = text;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            p++;
        if (*p != '#')
            break;
        while (*p && *p != '\n')
            p++;
    }
    {
        const size_t n = strlen(KEYS[K_VERSION]);
        return strncmp(p, KEYS[K_VERSION], n) == 0 &&
               (p[n] == '=' || p[n] == ' ' || p[n] == '\t');
    }
}

int er_rectfile_parse(er_rectification *r, const char *text, const char *name,
                      er_error *err)
{
    char *copy, *rest, *line;
    int seen[K_COUNT] = {0}, pinhole[2] = {0, 0}, noH[2] = {0, 0}, version = 0;
    int ln = 0, k, rc = ER_OK;
    size_t len = strlen(text);
    er_error e2;
    memset(r, 0, sizeof *r);
    if (!(copy = malloc(len + 1)))
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    memcpy(copy, text, len + 1);
    rest = copy;
    while (rc == ER_OK && (line = er_text_next_line(&rest, &ln)) != NULL) {
        char *eq, *key = line, *end;
        while (*key == ' ' || *key == '\t')
            key++;
        if (!*key || *key == '#' || *key == '\r')
            continue;
        if (!(eq = strchr(key, '='))) {
            rc = er_fail(err, ER_ERR, "%s:%d: expected key=value", name, ln);
            break;
        }
        for (end = eq; end > key && (end[-1] == ' ' || end[-1] == '\t'); end--)
            ;
        *end = '\0';
        for (k = 0; k < K_COUNT && strcmp(key, KEYS[k]) != 0; k++)
            ;
        if (k == K_COUNT)
            rc = er_fail(err, ER_ERR, "%s:%d: unknown key '%.60s' (not a rectification file "
                         "of version %d?)", name, ln, key, ER_RECTIFICATION_VERSION);
        else if (seen[k])
            rc = er_fail(err, ER_ERR, "%s:%d: %s given twice", name, ln, key);
        else if (k != K_VERSION && !seen[K_VERSION])
            rc = er_fail(err, ER_ERR, "%s:%d: the first key must be rectification= (the "
                         "version)", name, ln);
        else if (parse_value(r, k, eq + 1, pinhole, noH, &version, &e2) != ER_OK)
            rc = er_fail(err, ER_ERR, "%s:%d: %s", name, ln, e2.msg);
        else
            seen[k] = 1;
    }
    for (k = 0; rc == ER_OK && k < K_COUNT; k++)
        if (!seen[k])
            rc = er_fail(err, ER_ERR, "%s: %s= is missing", name, KEYS[k]);
    if (rc == ER_OK && noH[0] != noH[1])
        rc = er_fail(err, ER_ERR, "%s: image0_H and image1_H must both be 'none' or both be "
                     "homographies", name);
    if (rc == ER_OK) {
        r->has_H = !noH[0];
        for (k = 0; k < 2; k++)
            if (pinhole[k])
                er_lens_init(&r->lens[k], r->size[k][0], r->size[k][1], 0);
        if (er_rectification_check(r, &e2) != ER_OK)
            rc = er_fail(err, ER_ERR, "%s: %s", name, e2.msg);
    }
    free(copy);
    return rc;
}

int er_rectfile_read(er_rectification *r, const char *path, er_error *err)
{
    char *text = er_read_file(path, NULL, err);
    int rc;
    if (!text)
        return err ? err->code : ER_ERR_IO;
    rc = er_rectfile_parse(r, text, path, err);
    free(text);
    return rc;
}

int er_rectfile_read_homography(double *H, er_rectification *r, int *is_rect, int side,
                                const char *path, er_error *err)
{
    char *text = er_read_file(path, NULL, err);
    int rc;
    if (!text)
        return err ? err->code : ER_ERR_IO;
    *is_rect = er_rectfile_is(text);
    if (!*is_rect)
        rc = er_matrix_parse(H, 3, 3, text, path, err);
    else if ((rc = er_rectfile_parse(r, text, path, err)) == ER_OK) {
        if (!r->has_H)
            rc = er_fail(err, ER_ERR, "%s: the %s rectification has no homography (its "
                         "images and maps are rectify_polar's outputs)", path, r->method);
        else
            memcpy(H, r->H[side], 9 * sizeof *H);
    }
    free(text);
    return rc;
}

int er_rectfile_check_image(const er_rectification *r, int side, int w, int h,
                            const char *image, const char *name, er_error *err)
{
    if (w == r->size[side][0] && h == r->size[side][1])
        return ER_OK;
    return er_fail(err, ER_ERR, "%s is %dx%d but image %d of %s is %dx%d", image, w, h, side,
                   name, r->size[side][0], r->size[side][1]);
}

static void yaml_matrix(FILE *f, const char *key, const double *v, int rows, int cols)
{
    int i;
    fprintf(f, "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ ", key,
            rows, cols);
    for (i = 0; i < rows * cols; i++)
        fprintf(f, "%.17g%s", v[i], i + 1 < rows * cols ? ", " : " ]\n");
}

/* Image k's lens as OpenCV's K and coefficients: exact for a pinhole or an
 * OpenCV lens, fitted for a division lens (*err_px its distance). */
static int opencv_lens(double *K, double *D, int *nd, double *err_px, const er_rectification *r,
                       int k, er_error *err)
{
    er_lens L = r->lens[k];
    int i;
    *err_px = 0;
    if (L.kind == ER_LENS_DIVISION) {
        if (er_lens_is_pinhole(&L)) { /* K any: here the division lens' own scale */
            memset(&L, 0, sizeof L);
            L.kind = ER_LENS_OPENCV;
            L.fx = L.fy = r->lens[k].r0;
            L.ocx = r->lens[k].cx;
            L.ocy = r->lens[k].cy;
            L.nk = 5;
        } else if (er_lens_to_opencv(&L, err_px, &r->lens[k], r->size[k][0], r->size[k][1],
                                     err) != ER_OK)
            return ER_ERR;
    }
    memset(K, 0, 9 * sizeof *K);
    K[0] = L.fx;
    K[4] = L.fy;
    K[2] = L.ocx;
    K[5] = L.ocy;
    K[8] = 1;
    *nd = L.nk;
    for (i = 0; i < L.nk; i++)
        D[i] = L.k[i];
    return ER_OK;
}

int er_rectfile_write_opencv(const char *path, const er_rectification *r, er_error *err)
{
    er_atomic a;
    FILE *f;
    int k, nd[2];
    double K[2][9], D[2][ER_LENS_MAX_COEFFS], P[2][9], e[2];
    er_error e2;
    if (er_rectification_check(r, &e2) != ER_OK)
        return er_fail(err, ER_ERR, "%s: refusing to write the rectification: %s", path,
                       e2.msg);
    if (!r->has_H)
        return er_fail(err, ER_ERR, "%s: the %s rectification has no homography for OpenCV",
                       path, r->method);
    for (k = 0; k < 2; k++) {
        if (opencv_lens(K[k], D[k], &nd[k], &e[k], r, k, err) != ER_OK)
            return ER_ERR;
        er_mat3_mul(P[k], r->H[k], K[k]);
    }
    if (!(f = er_atomic_open(&a, path, err)))
        return ER_ERR_IO;
    fprintf(f, "%%YAML:1.0\n---\n");
    fprintf(f, "# epirect rectification in OpenCV's terms (src/io/er_rectfile.h): pinhole,\n"
               "# cv2.warpPerspective(im0, H0, canvas); with a lens, cv2.remap(im0,\n"
               "# *cv2.initUndistortRectifyMap(K0, D0, None, P0, canvas, cv2.CV_32FC1),\n"
               "# cv2.INTER_LINEAR); D0_error_px: the lens conversion's largest error\n");
    fprintf(f, "method: \"%s\"\nframing: \"%s\"\n", r->method, r->framing);
    fprintf(f, "size0: [ %d, %d ]\nsize1: [ %d, %d ]\ncanvas: [ %d, %d ]\n", r->size[0][0],
            r->size[0][1], r->size[1][0], r->size[1][1], r->canvas[0][0], r->canvas[0][1]);
    yaml_matrix(f, "F", r->F, 3, 3);
    for (k = 0; k < 2; k++) {
        char key[8];
        snprintf(key, sizeof key, "H%d", k);
        yaml_matrix(f, key, r->H[k], 3, 3);
        snprintf(key, sizeof key, "K%d", k);
        yaml_matrix(f, key, K[k], 3, 3);
        snprintf(key, sizeof key, "D%d", k);
        yaml_matrix(f, key, D[k], 1, nd[k]);
        fprintf(f, "D%d_error_px: %.6g\n", k, e[k]);
        snprintf(key, sizeof key, "P%d", k);
        yaml_matrix(f, key, P[k], 3, 3);
    }
    return er_atomic_commit(&a, err);
}
