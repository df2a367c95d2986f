/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_calibrated - rectification of a calibrated pair from its camera
 * matrices (Fusiello, Trucco, Verri 2000, seed 001): the rectifying
 * homographies T_k = Q_nk Q_ok^-1 of er_calibrated.h, then the project's
 * orientation and framing (the same for both images, so that the new
 * cameras still differ only in their optical centres), and optionally the
 * new camera matrices Pn_k = H_k Po_k (the framing included). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_calib_file.h"
#include "er_calibrated.h"
#include "er_cli.h"
#include "er_fundamental.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_png.h"
#include "er_rect_cli.h"
#include "er_rectify.h"
#include "er_rectify_pair.h"

#define PROG "rectify_calibrated"

static void mul34(double *Pn, const double *H, const double *P)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            Pn[4 * i + j] = H[3 * i] * P[j] + H[3 * i + 1] * P[4 + j] + H[3 * i + 2] * P[8 + j];
}

/* The pair's calibration in OpenCV's files (names ending .yml, .yaml, .xml,
 * possibly .gz, or a text beginning "%YAML" or "<?xml"): the camera
 * matrices Po_0 = M1 [I | 0], Po_1 = M2 [R | T] of
 * the undistorted images, and their lenses. */
static int is_opencv_file(const char *path)
{
    const char *ext[] = {".yml", ".yaml", ".xml", ".yml.gz", ".yaml.gz", ".xml.gz"};
    size_t n = strlen(path), k;
    char head[8] = "";
    FILE *f;
    for (k = 0; k < sizeof ext / sizeof *ext; k++) {
        size_t e = strlen(ext[k]);
        if (n > e && strcmp(path + n - e, ext[k]) == 0)
            return 1;
    }
    /* or by its first bytes, whatever its name (IPOL names uploads input_k.txt) */
    f = er_open_regular(path, NULL); /* (a FIFO: not waited on; refused when read) */
    if (!f)
        return 0;
    k = fread(head, 1, sizeof head - 1, f);
    fclose(f);
    head[k] = 0;
    return strncmp(head, "%YAML", 5) == 0 || strncmp(head, "<?xml", 5) == 0;
}

static int read_opencv(double (*Po)[12], er_lens *L, int *distorted, char **pos,
                       const int *w, const int *h, er_error *err)
{
    er_stereo_calib c;
    int k, i, j;
    if (er_calib_read(&c, pos[2], pos[3], err) != ER_OK)
        return ER_ERR;
    if (c.size[0] && (c.size[0] != w[0] || c.size[1] != h[0] || c.size[0] != w[1] ||
                      c.size[1] != h[1]))
        return er_fail(err, ER_ERR, "the calibration is of %dx%d images, the images are %dx%d "
                       "and %dx%d", c.size[0], c.size[1], w[0], h[0], w[1], h[1]);
    *distorted = 0;
    for (k = 0; k < 2; k++) {
        er_error e2;
        if (er_lens_opencv(&L[k], c.M[k], c.D[k], c.nd[k], &e2) != ER_OK)
            return er_fail(err, ER_ERR, "%s: camera %d: %s", pos[2], k + 1, e2.msg);
        for (i = 0; i < c.nd[k]; i++)
            *distorted |= c.D[k][i] != 0;
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            Po[0][4 * i + j] = j < 3 ? c.M[0][3 * i + j] : 0;
            Po[1][4 * i + j] = c.M[1][3 * i] * (j < 3 ? c.R[j] : c.T[0]) +
                               c.M[1][3 * i + 1] * (j < 3 ? c.R[3 + j] : c.T[1]) +
                               c.M[1][3 * i + 2] * (j < 3 ? c.R[6 + j] : c.T[2]);
        }
    return ER_OK;
}

typedef struct {
    const char *frame, *matches, *lens, *rect, *opencv;
    int raw, typo;
    double du0;
} opts_t;

static int run(char **pos, int npos, const opts_t *o, er_error *err)
{
    const char *frame = o->frame, *matches = o->matches, *lens_out = o->lens;
    const int raw = o->raw, typo = o->typo;
    const double du0 = o->du0;
    er_lens L[2];
    int opencv = is_opencv_file(pos[2]) || is_opencv_file(pos[3]), distorted = 0;
    double Po[2][12], T[2][9], Pn[2][12], e0[3], e1[3];
    er_rect_input in;
    er_calib_options opt;
    er_match *m = NULL;
    int n = 0, k, r = ER_ERR;
    er_frame mode = er_rect_cli_frame(frame);
    er_frame_result fr;
    er_calib_cameras cams;
    er_rect_errors re;
    er_rectification rf;
    char warning[sizeof ((er_pair *)0)->warning];
    memset(&in, 0, sizeof in);
    if (er_png_read_size(&in.w0, &in.h0, pos[0], err) != ER_OK ||
        er_png_read_size(&in.w1, &in.h1, pos[1], err) != ER_OK)
        return ER_ERR;
    if (opencv) {
        const int w[2] = {in.w0, in.w1}, h[2] = {in.h0, in.h1};
        if (!is_opencv_file(pos[2]) || !is_opencv_file(pos[3]))
            return er_fail(err, ER_ERR, "give two OpenCV files (intrinsics.yml extrinsics.yml) "
                           "or two camera matrices (P0.txt P1.txt), not one of each");
        if (read_opencv(Po, L, &distorted, pos, w, h, err) != ER_OK)
            return ER_ERR;
        if (distorted && !lens_out && !o->rect)
            return er_fail(err, ER_ERR_USAGE, "%s: the calibration has lens distortion: give "
                           "--rect FILE (the rectification file, with the lenses) or --lens "
                           "FILE (the warp and the metrics take it with H0, H1)", pos[2]);
    } else if (er_matrix_read(Po[0], 3, 4, pos[2], err) != ER_OK ||
               er_matrix_read(Po[1], 3, 4, pos[3], err) != ER_OK) {
        return ER_ERR;
    } else if (lens_out) {
        return er_fail(err, ER_ERR_USAGE, "--lens: camera matrices carry no lens (OpenCV's "
                       "calibration files do)");
    }
    if (matches && er_matches_read(&m, NULL, &n, matches, err) != ER_OK)
        return ER_ERR;
    if (m && (k = er_matches_check(m, n, in.w0, in.h0, in.w1, in.h1)) >= 0) {
        er_fail(err, ER_ERR, "%s: match %d is outside the images", matches, k + 1);
        goto done;
    }
    if (distorted) { /* the cameras are those of the undistorted images */
        if (m)
            er_lens_undistort_matches(m, n, L);
        in.lens = L;
    }
    opt.paper_typo = typo;
    opt.du0 = du0;
    {
        er_calib_rectification cr; /* the paper's T_k and Pn_k: --raw's output */
        if (er_calib_rectify(&cr, Po[0], Po[1], &opt, err) != ER_OK)
            goto done;
        memcpy(T[0], cr.T1, sizeof cr.T1);
        memcpy(T[1], cr.T2, sizeof cr.T2);
        memcpy(Pn[0], cr.Pn1, sizeof cr.Pn1);
        memcpy(Pn[1], cr.Pn2, sizeof cr.Pn2);
    }
    {
        double Fc[9];
        er_calib_fundamental(Fc, Po[0], Po[1]);
        if (!er_rect_input_set_F(&in, Fc)) {
            er_fail(err, ER_ERR, "the cameras' fundamental matrix has no epipoles");
            goto done;
        }
    }
    in.m = m;
    in.n = n;
    cams.P0 = Po[0];
    cams.P1 = Po[1];
    cams.opt = opt;
    in.data = &cams;
    memset(&fr, 0, sizeof fr);
    warning[0] = 0;
    if (!raw) { /* the checks, orientation and framing of every method */
        er_pair_params pp;
        er_pair pr;
        er_pair_params_default(&pp);
        pp.check_inliers = 0;              /* --matches are only measured */
        pp.frame.mode = mode;
        pp.frame.common_offset = 1;        /* the new cameras keep one principal point */
        if (er_rectify_pair(&pr, er_rectify_calibrated, &in, &pp, err) != ER_OK)
            goto done;
        for (k = 0; k < 2; k++) {
            /* Pn = H Po: same centre, new image frame, at the paper's scale
             * (H is T up to an affine map of the plane and a factor c, read
             * on their third rows) */
            const double *H = k ? pr.H1 : pr.H0;
            const double c = (H[6] * T[k][6] + H[7] * T[k][7] + H[8] * T[k][8]) /
                             (T[k][6] * T[k][6] + T[k][7] * T[k][7] + T[k][8] * T[k][8]);
            int i;
            mul34(Pn[k], H, Po[k]);
            for (i = 0; i < 12; i++)
                Pn[k][i] /= c;
            memcpy(T[k], H, sizeof T[k]);
        }
        fr = pr.frame;
        memcpy(warning, pr.warning, sizeof warning);
    } else {
        fr.W = in.w0;
        fr.H = in.h0;
        fr.scale = 1;
    }
    if (m && n > 0 && er_rect_errors_compute(&re, T[0], T[1], m, n, err) != ER_OK)
        goto done;
    {
        const int sizes[4] = {in.w0, in.h0, in.w1, in.h1};
        er_rectification_init(&rf, "calibrated", raw ? "raw" : er_frame_name(mode), in.F,
                              sizes, in.lens);
        er_rectification_set_H(&rf, T[0], T[1], fr.W, fr.H);
    }
    if (er_matrix_write(pos[4], T[0], 3, 3, err) != ER_OK)
        goto done;
    if (lens_out && er_lens_write(lens_out, L, err) != ER_OK)
        goto done;
    if (er_matrix_write(pos[5], T[1], 3, 3, err) != ER_OK ||
        (npos == 8 && (er_matrix_write(pos[6], Pn[0], 3, 4, err) != ER_OK ||
                       er_matrix_write(pos[7], Pn[1], 3, 4, err) != ER_OK)) ||
        er_rect_cli_write(o->rect, o->opencv, &rf, err) != ER_OK)
        goto done;
    er_rect_cli_print(&fr, m && n > 0 ? &re : NULL);
    {
        double Fn[9];
        memcpy(Fn, in.F, sizeof Fn);
        er_mat3_normalize(Fn);
        printf("camera_F=");
        for (k = 0; k < 9; k++)
            printf("%.17g%s", Fn[k], k < 8 ? " " : "\n");
    }
    printf("condition_residual=%.3g\n", er_rect_condition(in.F, T[0], T[1]));
    if (warning[0]) /* the check of the result: strong distortions are said */
        printf("warning=%s\n", warning);
    if (er_fund_epipoles(e0, e1, in.F)) {
        char b0[128], b1[128];
        er_epipole_format(b0, sizeof b0, e0);
        er_epipole_format(b1, sizeof b1, e1);
        printf("epipole0=%s\nepipole1=%s\n", b0, b1);
    }
    r = ER_OK;
done:
    free(m);
    return r;
}

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    if (npos == 7)
        return er_fail(err, ER_ERR_USAGE, "give both Pn0.txt and Pn1.txt, or neither");
    return run(pos, npos, o, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        ER_OPT_FRAME(&o.frame),
        {"matches", ER_OPT_STRING, &o.matches, NULL, 0, 0, NULL, "FILE",
         "report the rectification error of these matches (x0 y0 x1 y1)", 'i'},
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "with OpenCV's calibration files: write the lenses of both cameras (the file of "
         "orsa_fundamental --lens, OpenCV's model); H0, H1 then map undistorted pixels", 'o'},
        ER_OPT_RECT(&o.rect),
        ER_OPT_OPENCV(&o.opencv),
        {"raw", ER_OPT_FLAG, &o.raw, NULL, 0, 0, NULL, NULL,
         "write T1, T2, Pn1, Pn2 exactly as the paper's rectify (no orientation, framing)", 0},
        {"paper-typo", ER_OPT_FLAG, &o.typo, NULL, 0, 0, NULL, NULL,
         "as the printed code: [A2,R2,t2] = art(Po1), i.e. A = A1", 0},
        {"shift-u0", ER_OPT_DOUBLE, &o.du0, "0", -1e6, 1e6, NULL, "D",
         "add D to A(1,3) (the paper adds 160 for the Sport pair)", 0},
    };
    const er_cli cli = {
        PROG, "im0.png im1.png P0.txt P1.txt H0.txt H1.txt [Pn0.txt Pn1.txt]",
        "Rectification of a calibrated pair from its 3x4 camera matrices (Fusiello, "
        "Trucco, Verri 2000).",
        "  im0.png, im1.png  the images (only their sizes are read)\n"
        "  P0.txt, P1.txt    3x4 camera matrices (3 lines of 4 numbers), x ~ P X; or\n"
        "                    OpenCV's stereo calibration (.yml, .yaml, .xml: intrinsics\n"
        "                    with M1 D1 M2 D2, extrinsics with R T, as its stereo_calib\n"
        "                    writes them, read by cv::FileStorage): P0 = M1 [I|0],\n"
        "                    P1 = M2 [R|T] of the undistorted images, the lenses to --lens\n"
        "  H0.txt, H1.txt    output homographies, original -> rectified pixels\n"
        "  Pn0.txt, Pn1.txt  optional output: the new camera matrices (3x4)\n"
        "stdout: output_size=W H, with --matches rect_error_{mean,rms,max}_px=,\n"
        "  disparity_min=, disparity_max=; condition_residual= (against the F of\n"
        "  the cameras), epipole0=, epipole1=\n",
        opts, (int)(sizeof opts / sizeof *opts), 6, 8, "iiiioooo",
        ER_KEYS_FRAME
        ER_KEYS_RECT_ERRORS
        ER_KEYS_DISPARITY
        "camera_F condition_residual warning epipole0 epipole1"};
    return er_cli_run(&cli, argc, argv, body, &o);
}
