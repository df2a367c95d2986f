/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_rectfile - the rectification file (er_rectfile.h): write, read and
 * write again gives the same bytes, with and without lenses and for the
 * polar record; every bad input refused with a line naming the file and
 * what is wrong; the mapping of recorded pixels through it; the OpenCV
 * form's P = H K. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_rectfile.h"

static char dir[256];

static const char *path(const char *name)
{
    static char p[2][512];
    static int k;
    k = !k;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

static char *slurp(const char *name)
{
    er_error err;
    return er_read_file(path(name), NULL, &err);
}

static void sample(er_rectification *r, int lens)
{
    const double F[9] = {0, -1e-3, 0.2, 1e-3, 0, -0.3, -0.2, 0.3, 1e-4};
    const double H0[9] = {1.1, 0.01, -3, 0.002, 0.99, 4, 1e-5, 2e-6, 1};
    const double H1[9] = {0.98, -0.02, 7, -0.001, 1.01, 4.5, -1e-5, 3e-6, 1};
    const int sizes[4] = {640, 480, 600, 400};
    er_lens L[2];
    er_lens_init(&L[0], 640, 480, -0.12);
    er_lens_init(&L[1], 600, 400, 0.03);
    er_rectification_init(r, "loop_zhang", "valid", F, sizes, lens ? L : NULL);
    er_rectification_set_H(r, H0, H1, 700, 500);
}

/* text with the line of `key` replaced by `line` (or removed: NULL). */
static char *edit(const char *text, const char *key, const char *line)
{
    size_t n = strlen(text) + (line ? strlen(line) : 0) + 4;
    char *out = malloc(n), *o = out;
    const char *p = text;
    size_t klen = strlen(key);
    while (*p) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p + 1) : strlen(p);
        if (strncmp(p, key, klen) == 0 && p[klen] == '=') {
            if (line)
                o += sprintf(o, "%s\n", line);
        } else {
            memcpy(o, p, len);
            o += len;
        }
        p += len;
    }
    *o = '\0';
    return out;
}

static void refused(const char *text, const char *part, const char *why)
{
    er_rectification r;
    er_error err;
    er_error_clear(&err);
    check(er_rectfile_parse(&r, text, "rect.txt", &err) != ER_OK, "%s: accepted", why);
    check(strstr(err.msg, "rect.txt") != NULL, "%s: message '%s' does not name the file", why,
          err.msg);
    check(strstr(err.msg, part) != NULL, "%s: message '%s' lacks '%s'", why, err.msg, part);
    check(strchr(err.msg, '\n') == NULL, "%s: message of more than one line", why);
}

static void round_trip(int lens)
{
    er_rectification r, r2;
    er_error err;
    char *a, *b;
    sample(&r, lens);
    check(er_rectfile_write(path("a.txt"), &r, &err) == ER_OK, "write: %s", err.msg);
    check(er_rectfile_read(&r2, path("a.txt"), &err) == ER_OK, "read: %s", err.msg);
    check(er_rectfile_write(path("b.txt"), &r2, &err) == ER_OK, "write again: %s", err.msg);
    a = slurp("a.txt");
    b = slurp("b.txt");
    check(a && b && strcmp(a, b) == 0, "round trip (lens %d): the bytes differ", lens);
    check(memcmp(r.H, r2.H, sizeof r.H) == 0 && memcmp(r.F, r2.F, sizeof r.F) == 0,
          "round trip: the numbers differ");
    check(r2.lens[0].lambda == r.lens[0].lambda && r2.lens[1].r0 == r.lens[1].r0 &&
          r2.canvas[1][0] == 700 && r2.size[1][1] == 400 && r2.has_H == 1 &&
          strcmp(r2.method, "loop_zhang") == 0 && strcmp(r2.framing, "valid") == 0,
          "round trip: a field differs");
    check(er_rectfile_is(a), "a written file is recognised");
    free(a);
    free(b);
}

int main(void)
{
    er_rectification r;
    er_error err;
    char *text, *t;
    check(check_tmpdir(dir, sizeof dir, "test_rectfile") == 0, "mkdtemp");
    round_trip(0);
    round_trip(1);

    /* the polar record: no homography, two canvases */
    {
        er_rectification p, p2;
        const int sizes[4] = {100, 80, 100, 80};
        sample(&r, 0);
        er_rectification_init(&p, "polar", "polar", r.F, sizes, NULL);
        p.canvas[0][0] = 300;
        p.canvas[0][1] = p.canvas[1][1] = 900;
        p.canvas[1][0] = 280;
        check(er_rectfile_write(path("p.txt"), &p, &err) == ER_OK, "polar write: %s", err.msg);
        check(er_rectfile_read(&p2, path("p.txt"), &err) == ER_OK && !p2.has_H &&
              p2.canvas[1][0] == 280, "polar read: %s", err.msg);
        {
            double H[9];
            int is;
            check(er_rectfile_read_homography(H, &p2, &is, 0, path("p.txt"), &err) != ER_OK &&
                  strstr(err.msg, "no homography"), "polar as a homography: '%s'", err.msg);
        }
    }

    /* a bare matrix is read as one, a rectification file by its side */
    {
        double H[9];
        int is;
        sample(&r, 1);
        check(er_rectfile_write(path("a.txt"), &r, &err) == ER_OK, "write");
        check(er_rectfile_read_homography(H, &r, &is, 1, path("a.txt"), &err) == ER_OK && is &&
              H[2] == 7, "side 1's homography");
        check(er_matrix_write(path("h.txt"), r.H[0], 3, 3, &err) == ER_OK, "matrix");
        check(er_rectfile_read_homography(H, &r, &is, 1, path("h.txt"), &err) == ER_OK && !is &&
              H[2] == -3, "a bare homography");
    }

    /* the map of recorded pixels: H undistort(x) */
    {
        double qx, qy, u, v, x, y;
        er_match m = {100, 50, 200, 70};
        sample(&r, 1);
        er_lens_undistort(&u, &v, &r.lens[1], 200, 70);
        er_homog_apply(&x, &y, r.H[1], u, v);
        check(er_rectification_map(&qx, &qy, &r, 1, 200, 70) && qx == x && qy == y,
              "map: H undistort(x)");
        er_rectification_map_matches(&m, 1, &r);
        check(m.x1 == x && m.y1 == y, "map_matches: point 1 by image 1");
        check(fabs(m.x0 - 100) > 1, "map_matches: point 0 moved (lens 0, H0)");
    }

    /* every bad input: one line naming the file and what */
    sample(&r, 0);
    er_rectfile_write(path("a.txt"), &r, &err);
    text = slurp("a.txt");
    {   /* key, its line (NULL: removed), a part of the message, what */
        static const char *const bad[][4] = {
            {"rectification", "rectification=2", "version 2", "version"},
            {"rectification", NULL, "first key", "no version"},
            {"image1_H", NULL, "image1_H= is missing", "missing key"},
            {"F", "F=1 2 3 4 5 6 7 8 nan", "F: 9 finite", "NaN"},
            {"F", "F=1 2 3 4 5 6 7 8", "F: 9 finite", "8 numbers"},
            {"image0_size", "image0_size=640 480\nimage0_size=640 480", "given twice",
             "repeated key"},
            {"method", "method=loop_zhang\nspeed=3", "unknown key", "unknown"},
            {"image0_canvas", "image0_canvas=701 500", "one canvas", "two canvases"},
            {"image0_size", "image0_size=0 480", "image0_size", "zero size"},
            {"image0_size", "image0_size=100000 100000", "too large", "absurd size"},
            {"image0_H", "image0_H=1 0 0 0 1 0 0 0 0", "invertible", "singular H"},
            {"image1_H", "image1_H=none", "both be 'none'", "one H none"},
            {"image0_lens", "image0_lens=division nan 1 2 3", "image0_lens", "NaN lens"},
            {"image0_lens", "image0_lens=division -9.99 319.5 239.5 400", "pole",
             "a lens whose pole is inside the image"},
            {"image0_lens", "image0_lens=division 0 1 2 1e-300", "r0 at least", "r0 tiny"},
            {"framing", "framing=cropped", "framing", "unknown framing"},
            {"F", "F 1 2 3", "key=value", "no '='"}};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof *bad; i++) {
            refused(t = edit(text, bad[i][0], bad[i][1]), bad[i][2], bad[i][3]);
            free(t);
        }
    }
    refused("", "missing", "empty");
    free(text);

    /* a record that does not hold is not written */
    sample(&r, 0);
    r.H[1][8] = NAN;
    check(er_rectfile_write(path("bad.txt"), &r, &err) != ER_OK &&
          access(path("bad.txt"), F_OK) != 0, "an inconsistent record is not written");

    /* OpenCV's form: P = H K, exact coefficients for a pinhole */
    sample(&r, 0);
    check(er_rectfile_write_opencv(path("r.yml"), &r, &err) == ER_OK, "yaml: %s", err.msg);
    text = slurp("r.yml");
    check(text && strncmp(text, "%YAML:1.0\n---\n", 14) == 0 && strstr(text, "H0: !!opencv") &&
          strstr(text, "P1: !!opencv") && strstr(text, "D0_error_px: 0\n") &&
          strstr(text, "canvas: [ 700, 500 ]"), "yaml content");
    free(text);

    unlink(path("a.txt"));
    unlink(path("b.txt"));
    unlink(path("p.txt"));
    unlink(path("h.txt"));
    unlink(path("r.yml"));
    rmdir(dir);
    return check_report("test_rectfile");
}
