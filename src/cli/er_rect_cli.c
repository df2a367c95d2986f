/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rect_cli.c - see er_rect_cli.h */
#include "er_rect_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_fundamental.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_png.h"
#include "er_rectfile.h"
#include "er_rectify_pair.h"

static void print_epipole(const char *name, const double *e)
{
    char buf[128];
    er_epipole_format(buf, sizeof buf, e);
    printf("%s=%s\n", name, buf);
}

typedef struct {
    const char *frame, *lens, *rect, *opencv, *name;
    double margin;
    er_rectifier method;
    int exact;
} opts_t;

int er_rect_cli_write(const char *rect, const char *opencv, const er_rectification *rf,
                      er_error *err)
{
    if (rect && er_rectfile_write(rect, rf, err) != ER_OK)
        return ER_ERR;
    return opencv ? er_rectfile_write_opencv(opencv, rf, err) : ER_OK;
}

static int run(char **pos, const opts_t *o, er_error *err)
{
    er_rect_input in;
    er_lens L[2];
    er_match *m = NULL;
    er_pair_params pp;
    er_rectified rd;
    int r = ER_ERR;
    memset(&in, 0, sizeof in);
    er_pair_params_default(&pp);
    if (er_png_read_size(&in.w0, &in.h0, pos[0], err) != ER_OK ||
        er_png_read_size(&in.w1, &in.h1, pos[1], err) != ER_OK ||
        er_matrix_read(in.F, 3, 3, pos[2], err) != ER_OK ||
        er_matches_read(&m, NULL, &in.n, pos[3], err) != ER_OK ||
        (o->lens && er_lens_read(L, o->lens, err) != ER_OK))
        goto done;
    in.m = m;
    in.lens = o->lens ? L : NULL;
    pp.margin = o->margin;
    pp.exact = o->exact;
    pp.frame.mode = er_rect_cli_frame(o->frame);
    if (er_rectify_recorded(&rd, o->method, o->name, &in, &pp, err) != ER_OK) {
        if (rd.culprit) { /* the file refused, named */
            char msg[sizeof err->msg];
            memcpy(msg, err->msg, sizeof msg);
            er_fail(err, ER_ERR, "%.200s: %.300s", pos[rd.culprit == 'F' ? 2 : 3], msg);
        }
        goto done;
    }
    if (er_matrix_write(pos[4], rd.pair.H0, 3, 3, err) != ER_OK ||
        er_matrix_write(pos[5], rd.pair.H1, 3, 3, err) != ER_OK ||
        er_rect_cli_write(o->rect, o->opencv, &rd.rect, err) != ER_OK)
        goto done;
    er_rect_cli_print_rectified(&rd);
    r = ER_OK;
done:
    free(m);
    return r;
}

void er_rect_cli_print_rectified(const er_rectified *rd)
{
    er_rect_cli_print(&rd->pair.frame, rd->have_errors ? &rd->errors : NULL);
    printf("condition_residual=%.3g\n", rd->pair.condition);
    print_epipole("epipole0", rd->e0);
    print_epipole("epipole1", rd->e1);
    fputs(rd->report, stdout);
    if (rd->pair.warning[0]) /* the check of the result: strong distortions are said */
        printf("warning=%s\n", rd->pair.warning);
}

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    (void)npos;
    return run(pos, ctx, err);
}

int er_rect_cli_check_F(const double *F, const char *name, er_error *err)
{
    er_error e2;
    if (er_rect_check_F(F, &e2) != ER_OK)
        return er_fail(err, ER_ERR, "%s: %s", name, e2.msg);
    return ER_OK;
}

int er_rect_cli_main(int argc, char **argv, const char *prog, const char *purpose,
                     er_rectifier method, int exact, const char *keys)
{
    opts_t o;
    const er_opt opts[] = {
        ER_OPT_FRAME(&o.frame),
        {"margin", ER_OPT_DOUBLE, &o.margin, "0.02", 0, 10, NULL, "M",
         "refuse epipoles within M image diagonals of an image", 0},
        ER_OPT_LENS(&o.lens),
        ER_OPT_RECT(&o.rect),
        ER_OPT_OPENCV(&o.opencv),
    };
    er_cli cli;
    o.name = strncmp(prog, "rectify_", 8) == 0 ? prog + 8 : prog;
    o.method = method;
    o.exact = exact;
    cli.prog = prog;
    cli.synopsis = "im0.png im1.png F.txt inliers.txt H0.txt H1.txt";
    cli.roles = "iiiioo";
    cli.purpose = purpose;
    cli.files =
        "  im0.png, im1.png  the images (only their sizes are read)\n"
        "  F.txt             fundamental matrix, x1^T F x0 = 0 (3 lines of 3 numbers)\n"
        "  inliers.txt       matches x0 y0 x1 y1 consistent with F (recorded pixels: with\n"
        "                    --lens they are undistorted first)\n"
        "  H0.txt, H1.txt    output homographies: original -> rectified pixel coordinates\n"
        "stdout: output_size=W H (both rectified images), rect_error_mean_px=,\n"
        "  rect_error_rms_px=, rect_error_max_px= (|y0' - y1'| on the inliers),\n"
        "  disparity_min=, disparity_max= (x1' - x0'), epipole0=, epipole1=\n"
        "  (with --lens: H maps undistorted pixels; the errors are the undistorted inliers')\n";
    cli.opts = opts;
    cli.nopts = (int)(sizeof opts / sizeof *opts);
    cli.npos_min = cli.npos_max = 6;
    cli.keys = keys;
    return er_cli_run(&cli, argc, argv, body, &o);
}

er_frame er_rect_cli_frame(const char *name)
{
    int f = er_frame_parse(name);
    return f < 0 ? ER_FRAME_VALID : (er_frame)f;
}

void er_rect_cli_print_disparity(const er_disparity *d)
{
    printf("disparity_min=%.6g\ndisparity_max=%.6g\n", d->min, d->max);
    printf("disparity_raw_min=%.6g\ndisparity_raw_max=%.6g\n", d->raw_min, d->raw_max);
    printf("disparity_inside_fraction=%.6g\n", d->inside_fraction);
}

void er_rect_cli_print(const er_frame_result *f, const er_rect_errors *e)
{
    printf("output_size=%d %d\n", f->W, f->H);
    printf("frame_shift_px=%.6g\nframe_scale=%.6g\n", f->shift, f->scale);
    printf("inliers_outside=%d\n", f->inliers_outside);
    printf("valid_fraction=%.4f %.4f\n", f->valid_fraction[0], f->valid_fraction[1]);
    if (e) {
        printf("rect_error_mean_px=%.6g\nrect_error_rms_px=%.6g\nrect_error_max_px=%.6g\n",
               e->err_mean, e->err_rms, e->err_max);
        er_rect_cli_print_disparity(&e->disp);
    }
}

int er_rect_cli_image_read(er_rect_cli_image *im, const char *path, const char *side_name,
                           const char *lens_path, er_error *err)
{
    memset(im, 0, sizeof *im);
    im->side = side_name ? atoi(side_name) : 0;
    if (er_rectfile_read_homography(im->H, &im->rf, &im->is_rect, im->side, path, err) != ER_OK)
        return ER_ERR;
    if (im->is_rect && !side_name)
        return er_fail(err, ER_ERR_USAGE, "%s is a rectification file: say which of its "
                       "images this is, --side 0 or --side 1", path);
    if (im->is_rect && lens_path)
        return er_fail(err, ER_ERR_USAGE, "--lens with a rectification file, which holds the "
                       "lenses (%s)", path);
    er_mat3_normalize(im->H); /* any scale: 1e300 H is H */
    if (im->is_rect)
        im->L = im->rf.lens[im->side];
    else if (lens_path) {
        er_lens L[2];
        if (er_lens_read(L, lens_path, err) != ER_OK)
            return ER_ERR;
        im->L = L[im->side];
    } else
        er_lens_init(&im->L, 1, 1, 0);
    im->have_lens = !er_lens_is_pinhole(&im->L);
    return ER_OK;
}
