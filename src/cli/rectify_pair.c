/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_pair - the whole chain in one process: two images in, their
 * rectification file and rectified pair out.
 *
 * The library's pipeline (er_pipeline.h: the matches, F by ORSA, one or
 * every uncalibrated method), then warp_epipolar's resampling of each
 * image (er_warp_cli.h) and compose_pair's composite, each input decoded
 * once and nothing written and read back between the steps.  Its outputs
 * equal byte for byte those of the chain of single executables given the
 * same options (tests/test_rectify_pair.py):
 *     sift_match, orsa_fundamental, rectify_METHOD --rect,
 *     warp_epipolar --side 0 / --side 1, compose_pair.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "er_cli.h"
#include "er_compose.h"
#include "er_flann.h"
#include "er_fund_refine.h"
#include "er_gluckman.h"
#include "er_hartley.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_loop_zhang.h"
#include "er_outputs.h"
#include "er_pipeline.h"
#include "er_png.h"
#include "er_qe_solve.h"
#include "er_rect_cli.h"
#include "er_rectfile.h"
#include "er_sift.h"
#include "er_stage_cli.h"
#include "er_warp_cli.h"

#define PROG "rectify_pair"

static const struct {
    const char *name;
    er_rectifier method;
    int exact;
} METHODS[] = {{"hartley", er_rectify_hartley, 1},
               {"loop_zhang", er_rectify_loop_zhang, 1},
               {"gluckman", er_rectify_gluckman, 1},
               {"quasi_euclidean", er_rectify_quasi_euclidean, 0}};
#define NMETHODS 4

typedef struct {
    er_match_opts m;
    er_fund_opts f;
    er_warp_opts w;
    const char *method, *frame, *composite, *opencv, *matches, *inliers, *F, *lens;
    double margin;
} opts_t;

/* The outputs: per method rect.txt, rect0.png, rect1.png, --composite,
 * --opencv (with --method all, each named with the method before its
 * extension), then --matches, --inliers, --F, --lens. */
enum { O_RECT, O_RECT0, O_RECT1, O_COMPOSITE, O_OPENCV, O_PER_METHOD };
enum { O_MATCHES = NMETHODS * O_PER_METHOD, O_INLIERS, O_F, O_LENS, O_COUNT };

typedef struct {
    char *path[O_COUNT]; /* the targets' names (NULL: not asked), then the temporaries */
    char *own[O_COUNT];  /* the names made here (freed) */
} outputs_t;

/* name with "_method" before its extension: rect.txt -> rect_hartley.txt. */
static char *method_name(const char *name, const char *method, er_error *err)
{
    const char *slash = strrchr(name, '/'), *dot = strrchr(name, '.');
    size_t n = strlen(name), at = dot && (!slash || dot > slash) && dot != (slash ? slash + 1
                                                                               : name)
                                   ? (size_t)(dot - name) : n;
    char *s = malloc(n + strlen(method) + 2);
    if (!s) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        return NULL;
    }
    memcpy(s, name, at);
    sprintf(s + at, "_%s%s", method, name + at);
    return s;
}

static int plan_outputs(outputs_t *out, char **pos, int npos, const opts_t *o,
                        const int *use, int all, er_error *err)
{
    int k, j;
    const char *per[O_PER_METHOD];
    per[O_RECT] = npos == 5 ? pos[2] : NULL;
    per[O_RECT0] = npos == 5 ? pos[3] : NULL;
    per[O_RECT1] = npos == 5 ? pos[4] : NULL;
    per[O_COMPOSITE] = o->composite;
    per[O_OPENCV] = o->opencv;
    memset(out, 0, sizeof *out);
    for (k = 0; k < NMETHODS; k++)
        for (j = 0; use[k] && j < O_PER_METHOD; j++) {
            char **p = &out->path[k * O_PER_METHOD + j];
            if (!per[j])
                continue;
            if (!all) {
                *p = (char *)per[j];
                continue;
            }
            if (!(*p = out->own[k * O_PER_METHOD + j] = method_name(per[j], METHODS[k].name, err)))
                return ER_ERR;
        }
    out->path[O_MATCHES] = (char *)o->matches;
    out->path[O_INLIERS] = (char *)o->inliers;
    out->path[O_F] = (char *)o->F;
    out->path[O_LENS] = (char *)o->lens;
    return ER_OK;
}

static double now(void)
{
    return (double)clock() / CLOCKS_PER_SEC;
}

/* A copy of an image (the warp prepares its input in place). */
static er_image *copy_image(const er_image *im, er_error *err)
{
    er_image *c = er_image_new(im->w, im->h, im->c, err);
    if (c)
        memcpy(c->data, im->data, (size_t)im->w * im->h * im->c * sizeof *c->data);
    return c;
}

/* Image k of rectification rf warped to out (warp_epipolar --side k). */
static int warp(er_image **result, double *valid, const er_rectification *rf, int k,
                const er_image *im, const char *out, int keep, const opts_t *o, er_error *err)
{
    er_warp_job job;
    er_image *in = copy_image(im, err);
    int r;
    if (!in)
        return ER_ERR;
    memset(&job, 0, sizeof job);
    job.image = k ? "image 1" : "image 0";
    job.homography = "the rectification";
    job.out = out;
    memcpy(job.H, rf->H[k], sizeof job.H);
    er_mat3_normalize(job.H); /* as warp_epipolar reads it */
    job.L = rf->lens[k];
    job.have_lens = !er_lens_is_pinhole(&job.L);
    job.W = rf->canvas[k][0];
    job.H_out = rf->canvas[k][1];
    job.quiet = 1;
    job.keep = keep;
    r = er_warp_cli_run(&job, in, &o->w, err);
    *result = job.result;
    *valid = job.valid_fraction;
    return r;
}

/* compose_pair's composite of the two rectified images (its defaults). */
static int composite(const char *path, er_image *const *im, int level, er_error *err)
{
    er_compose_layout L;
    er_canvas *cv;
    int k, r = ER_ERR;
    er_compose_plan(&L, (const int[4]){im[0]->w, im[0]->h, im[1]->w, im[1]->h}, 4, 0);
    if (!(cv = er_canvas_new(L.W, L.H, err)))
        return ER_ERR;
    for (k = 0; k < 2; k++)
        if (er_compose_place(cv, &L, k, im[k], err) != ER_OK)
            goto done;
    r = er_png_write8(path, cv->rgb, L.W, L.H, 3, level, err);
done:
    er_canvas_delete(cv);
    return r;
}

/* One method: its rectification, its files, its figures. */
static int one_method(const er_pipeline_result *pr, int k, er_image *const *im,
                      char *const *path, const opts_t *o, er_error *err)
{
    er_rectified rd;
    er_pair_params pp;
    er_image *res[2] = {NULL, NULL};
    double valid[2], t0 = now(), t1;
    int side, r = ER_ERR;
    er_pair_params_default(&pp);
    pp.margin = o->margin;
    pp.exact = METHODS[k].exact;
    pp.frame.mode = er_rect_cli_frame(o->frame);
    if (er_pipeline_rectify(&rd, pr, METHODS[k].method, METHODS[k].name, &pp, err) != ER_OK)
        return ER_ERR;
    t1 = now();
    if (er_rect_cli_write(path[O_RECT], path[O_OPENCV], &rd.rect, err) != ER_OK)
        return ER_ERR;
    for (side = 0; side < 2; side++)
        if (warp(&res[side], &valid[side], &rd.rect, side, im[side],
                 path[O_RECT0 + side], path[O_COMPOSITE] != NULL, o, err) != ER_OK)
            goto done;
    if (path[O_COMPOSITE] && composite(path[O_COMPOSITE], res, o->w.level, err) != ER_OK)
        goto done;
    printf("method=%s\n", METHODS[k].name);
    er_rect_cli_print_rectified(&rd);
    printf("rectified_valid_fraction=%.6g %.6g\n", valid[0], valid[1]);
    printf("rectify_seconds=%.4f\nwarp_seconds=%.4f\n", t1 - t0, now() - t1);
    r = ER_OK;
done:
    er_image_delete(res[0]);
    er_image_delete(res[1]);
    return r;
}

/* The files of the first two stages, as sift_match and orsa_fundamental
 * write them. */
static int stage_files(char *const *path, const er_pipeline_result *pr, er_error *err)
{
    return (path[O_MATCHES] && er_matches_write(path[O_MATCHES], pr->match.m, pr->match.n,
                                                err) != ER_OK) ||
           (path[O_INLIERS] && er_matches_write(path[O_INLIERS], pr->inliers, pr->ninliers,
                                                err) != ER_OK) ||
           (path[O_F] && er_matrix_write(path[O_F], pr->fund.F, 3, 3, err) != ER_OK) ||
           (path[O_LENS] && er_lens_write(path[O_LENS], pr->fund.lens, err) != ER_OK)
           ? ER_ERR : ER_OK;
}

static int run(char **pos, const opts_t *o, char **path, er_error *err)
{
    er_image *im[2] = {NULL, NULL};
    er_pipeline_params p;
    er_pipeline_result pr;
    int k, done = 0, r = ER_ERR, all = strcmp(o->method, "all") == 0;
    int none = strcmp(o->method, "none") == 0;
    double t0;
    memset(&pr, 0, sizeof pr);
    er_pipeline_params_default(&p);
    er_match_opts_params(&p.match, &o->m);
    p.match.detect = er_sift_detect_pair;
    p.match.flann = er_flann_match;
    er_fund_opts_params(&p.fund, &o->f);
    p.fund.refine = o->f.refine ? er_fund_refine_sampson : NULL;
    for (k = 0; k < 2; k++) /* SIFT's memory limit, before decoding */
        if (er_sift_check_file(pos[k], o->m.max_pixels, err) != ER_OK)
            return ER_ERR;
    for (k = 0; k < 2; k++) /* grey when nothing is resampled (sift_match's) */
        if ((none ? er_png_read_grey(&im[k], pos[k], err) : er_png_read(&im[k], pos[k], err)) !=
            ER_OK)
            goto fail;
    t0 = now();
    /* without a method, the images are needed no more once SIFT's copies
     * exist: released (sift_match's peak) */
    if ((none ? er_pipeline_fit_release(&pr, &im[0], &im[1], &p, err)
              : er_pipeline_fit(&pr, im[0], im[1], &p, err)) != ER_OK)
        goto fail;
    if (stage_files(path, &pr, err) != ER_OK)
        goto fail;
    er_match_print(&pr.match, p.match.subpixel);
    er_fund_print(&pr.fund, &p.fund, pr.match.n,
                  (const int[4]){pr.size[0][0], pr.size[0][1], pr.size[1][0], pr.size[1][1]});
    printf("fit_seconds=%.4f\n", now() - t0);
    for (k = 0; k < NMETHODS; k++) {
        if (!all && strcmp(o->method, METHODS[k].name) != 0)
            continue;
        if (one_method(&pr, k, im, path + k * O_PER_METHOD, o, err) == ER_OK) {
            done++;
            continue;
        }
        if (!all)
            goto fail;
        /* with every method, one that refuses the pair is said, the others run */
        printf("method=%s\nmethod_error=%s\n", METHODS[k].name, err->msg);
        er_error_clear(err);
    }
    if (!done && !none) {
        er_fail(err, ER_ERR, "no method rectified the pair");
        goto fail;
    }
    r = ER_OK;
fail:
    er_image_delete(im[0]);
    er_image_delete(im[1]);
    er_pipeline_result_free(&pr);
    return r;
}

/* The outputs' names depend on --method: planned, checked and committed
 * here (all together or none), not by er_cli_run. */
static int body(char **pos, int npos, void *ctx, er_error *err)
{
    opts_t *o = ctx;
    outputs_t out;
    er_outputs outs;
    const char *in[2] = {pos[0], pos[1]};
    const char *names[O_COUNT];
    int use[NMETHODS], k, r, all = strcmp(o->method, "all") == 0;
    if (strcmp(o->method, "none") == 0 ? npos != 2 : npos != 5)
        return er_fail(err, ER_ERR_USAGE, strcmp(o->method, "none") == 0
                       ? "--method none writes no rectification: give the two images alone "
                         "(and --matches, --inliers, --F, --lens)"
                       : "expected 5 file arguments (im0.png im1.png rect.txt rect0.png "
                         "rect1.png), got %d", npos);
    for (k = 0; k < NMETHODS; k++)
        use[k] = all || strcmp(o->method, METHODS[k].name) == 0;
    if ((r = plan_outputs(&out, pos, npos, o, use, all, err)) == ER_OK) {
        for (k = 0; k < O_COUNT; k++)
            names[k] = out.path[k];
        r = er_outputs_check(in, 2, names, O_COUNT, err);
    }
    if (r == ER_OK && (r = er_outputs_begin(&outs, out.path, O_COUNT, err)) == ER_OK) {
        r = run(pos, o, out.path, err);
        if (r == ER_OK && (fflush(stdout) != 0 || ferror(stdout)))
            r = er_fail(err, ER_ERR_IO, "cannot write the standard output");
        if (r == ER_OK)
            r = er_outputs_commit(&outs, err);
        else {
            er_outputs_explain(&outs, err->msg, sizeof err->msg);
            er_outputs_abort(&outs);
        }
    }
    for (k = 0; k < O_COUNT; k++)
        free(out.own[k]);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"method", ER_OPT_CHOICE, &o.method, "loop_zhang", 0, 0,
         "hartley|loop_zhang|gluckman|quasi_euclidean|all|none", NULL,
         "the rectifier; all: every one, each output named with the method before its "
         "extension (rect_hartley.txt, rect0_hartley.png, ...), a method that refuses the "
         "pair said (method_error=) and the others written; none: the matches and F alone "
         "(sift_match and orsa_fundamental in one process: the two images the only "
         "arguments, the files by --matches, --inliers, --F, --lens)", 0},
        ER_OPT_FRAME(&o.frame),
        {"margin", ER_OPT_DOUBLE, &o.margin, "0.02", 0, 10, NULL, "M",
         "refuse epipoles within M image diagonals of an image", 0},
        {"lines", ER_OPT_INT, &o.w.lines, "0", 0, 10000, NULL, "N",
         "draw N evenly spaced horizontal epipolar lines on the rectified images", 0},
        {"interp", ER_OPT_CHOICE, &o.w.interp, "bicubic", 0, 0, "bilinear|bicubic|spline",
         NULL, "interpolation (as warp_epipolar)", 0},
        {"no-antialias", ER_OPT_FLAG, &o.w.noaa, NULL, 0, 0, NULL, NULL,
         "no anti-aliasing where H shrinks the image (as warp_epipolar)", 0},
        {"threads", ER_OPT_INT, &o.w.threads, "2", 1, 16, NULL, "T",
         "number of threads of the resampling", 0},
        ER_OPT_COMPRESSION(&o.w.level),
        {"composite", ER_OPT_STRING, &o.composite, NULL, 0, 0, NULL, "FILE",
         "also write the side-by-side composite (compose_pair's)", 0},
        ER_OPT_OPENCV(&o.opencv),
        {"matches", ER_OPT_STRING, &o.matches, NULL, 0, 0, NULL, "FILE",
         "also write the matches (sift_match's file)", 0},
        {"inliers", ER_OPT_STRING, &o.inliers, NULL, 0, 0, NULL, "FILE",
         "also write F's inliers (orsa_fundamental's file)", 0},
        {"F", ER_OPT_STRING, &o.F, NULL, 0, 0, NULL, "FILE", "also write F (3x3)", 0},
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "also write the lenses (orsa_fundamental --lens's file)", 0},
        ER_OPTS_MATCH(o.m),
        ER_OPTS_FUND(o.f),
    };
    const er_cli cli = {
        PROG, "im0.png im1.png [rect.txt rect0.png rect1.png]",
        "Two images to their rectified pair in one process: SIFT matches, F by ORSA, a "
        "rectifier, the warp (as the chain of single executables).",
        "  (the uncalibrated homography methods: rectify_calibrated and rectify_polar\n"
        "  remain their own programs, with cameras and a resampler of their own)\n"
        "  im0.png, im1.png     the pair (any PNG)\n"
        "  rect.txt             output: the rectification file (src/io/er_rectfile.h)\n"
        "  rect0.png, rect1.png output: the rectified images, on the file's canvas\n"
        "stdout: sift_match's keys, orsa_fundamental's, fit_seconds=; then for each method\n"
        "  method=NAME and a rectifier's keys, rectified_valid_fraction= (of each\n"
        "  rectified image), rectify_seconds=, warp_seconds= (CPU), or method_error=\n",
        opts, (int)(sizeof opts / sizeof *opts), 2, 5, "ii---",
        ER_KEYS_MATCH ER_KEYS_FUND ER_KEYS_RECTIFIER ER_KEYS_QUASI_EUCLIDEAN
        "fit_seconds method method_error rectified_valid_fraction rectify_seconds "
        "warp_seconds"};
    memset(&o, 0, sizeof o);
    o.w.interp = "bicubic";
    er_sift_keep_memory();
    return er_cli_run(&cli, argc, argv, body, &o);
}
