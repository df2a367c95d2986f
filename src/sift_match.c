/* sift_match - SIFT keypoints of two images matched by Lowe's ratio test.
 *
 * Lowe, "Distinctive image features from scale-invariant keypoints",
 * IJCV 60(2), 2004, doi:10.1023/B:VISI.0000029664.99615.94.
 * Keypoints and descriptors by OpenCV (er_sift.h); matching here (er_nn.h).
 */
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_image.h"
#include "er_io.h"
#include "er_nn.h"
#include "er_png.h"
#include "er_sift.h"

#define PROG "sift_match"

static int run(const char *in0, const char *in1, const char *out, double ratio,
               int mutual, int max_features, er_error *err)
{
    const char *in[2] = {in0, in1};
    er_features *f[2] = {NULL, NULL};
    er_image *g[2] = {NULL, NULL};
    er_match *m = NULL;
    int k, n = 0, r = ER_ERR;
    for (k = 0; k < 2; k++) {
        er_image *im = NULL;
        if (er_png_read(&im, in[k], err) != ER_OK)
            goto done;
        g[k] = er_image_grey(im, err);
        er_image_delete(im);
        if (!g[k])
            goto done;
    }
    if (er_sift_detect_pair(&f[0], &f[1], g[0], g[1], max_features, err) != ER_OK)
        goto done;
    if (er_nn_match(&m, &n, f[0], f[1], ratio, mutual, err) != ER_OK)
        goto done;
    if (er_matches_write(out, m, n, err) != ER_OK)
        goto done;
    printf("keypoints0=%d\nkeypoints1=%d\nmatches=%d\n", f[0]->n, f[1]->n, n);
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    er_features_delete(f[0]);
    er_features_delete(f[1]);
    free(m);
    return r;
}

typedef struct {
    double ratio;
    int mutual, max_features;
} opts_t;

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    (void)npos;
    return run(pos[0], pos[1], pos[2], o->ratio, o->mutual, o->max_features, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"ratio", ER_OPT_DOUBLE, &o.ratio, "0.6", 1e-6, 1.0, NULL, "R",
         "Lowe's ratio: keep a match when d1 < R d2"},
        {"mutual", ER_OPT_FLAG, &o.mutual, NULL, 0, 0, NULL, NULL,
         "keep only mutual nearest neighbours"},
        {"max-features", ER_OPT_INT, &o.max_features, "0", 0, 1e9, NULL, "N",
         "keep the N strongest keypoints per image (0 = all)"},
    };
    const er_cli cli = {
        PROG, "im0.png im1.png matches.txt",
        "SIFT keypoints of both images (OpenCV), matched by nearest neighbour and ratio test.",
        "  im0.png, im1.png  input images (any PNG; colour is converted to grey)\n"
        "  matches.txt       output, one match per line: x0 y0 x1 y1\n"
        "stdout: keypoints0=, keypoints1=, matches= lines\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3};
    return er_cli_run(&cli, argc, argv, body, &o);
}
