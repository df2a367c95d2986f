/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_warp - resampling: an integer translation reproduces the image
 * exactly (every interpolation); the mask marks what maps inside; outside
 * gets the fill; a smooth image shifted by half a pixel matches the analytic
 * value within 0.5 grey levels (bicubic, spline); a fine pattern shrunk by 3
 * comes out grey with anti-aliasing and aliased without. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_warp.h"

#define W 64
#define H 48

static double smooth(double x, double y)
{
    return 128 + 60 * sin(0.2 * x) * cos(0.15 * y);
}

/* The spline prefilter on threads: the same coefficients whatever the
 * number of threads (rows, then blocks of 64 columns: an RGB image 150
 * wide has 450 columns, 7 full blocks and a partial one), and they
 * interpolate: at the pixel centres the spline gives back the samples. */
static void test_spline_threads(void)
{
    er_error err;
    const int w = 150, h = 37;
    er_image *a = er_image_new(w, h, 3, &err), *b = er_image_new(w, h, 3, &err);
    size_t i, n = (size_t)w * h * 3, diff = 0;
    double worst = 0;
    int x, y, k;
    for (i = 0; i < n; i++)
        a->data[i] = b->data[i] = (float)((i * 2654435761u) % 256);
    check(er_warp_prepare(a, ER_INTERP_SPLINE, 1, &err) == ER_OK &&
              er_warp_prepare(b, ER_INTERP_SPLINE, 3, &err) == ER_OK, "prefilter");
    for (i = 0; i < n; i++)
        diff += a->data[i] != b->data[i];
    check(diff == 0, "1 and 3 threads: %zu coefficients differ", diff);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            float v[3];
            double p[3];
            er_warp_levels one;
            memset(&one, 0, sizeof one);
            one.n = 1;
            one.level[0] = a;
            p[0] = x;
            p[1] = y;
            p[2] = 1;
            er_warp_levels_sample(v, &one, p, ER_INTERP_SPLINE, 0);
            for (k = 0; k < 3; k++) {
                double s = (double)((((size_t)y * w + x) * 3 + k) * 2654435761u % 256);
                worst = fmax(worst, fabs(v[k] - s));
            }
        }
    check(worst < 1e-3, "the spline interpolates the samples: off by %g", worst);
    er_image_delete(a);
    er_image_delete(b);
}

/* Outputs wider than a tile (256 columns) and shrinking ones (the levels'
 * path): the mask and the samples of an integer translation, grey and RGB. */
static void test_wide(void)
{
    er_error err;
    const int w = 600, h = 40;
    int c, k;
    for (c = 1; c <= 3; c += 2)
        for (k = 0; k < 3; k++) {
            er_interp it = k == 0 ? ER_INTERP_BILINEAR : k == 1 ? ER_INTERP_BICUBIC : ER_INTERP_SPLINE;
            er_image *im = er_image_new(w, h, c, &err), *ref = er_image_new(w, h, c, &err);
            unsigned char *out = malloc((size_t)w * h * c), *mask = malloc((size_t)w * h);
            double Hinv[9] = {1, 0, -3, 0, 1, 2, 0, 0, 1};
            size_t i;
            int x, y, q, bad = 0;
            for (i = 0; i < (size_t)w * h * c; i++)
                im->data[i] = ref->data[i] = (float)((i * 40503u) % 251);
            er_warp_prepare(im, it, 2, &err);
            er_warp_to_bytes(&(er_warp_target){out, c, mask, w, h, 9, 2}, im, Hinv, it, 1, NULL);
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    int in = x - 3 >= 0 && y + 2 < h;
                    bad += (mask[x + w * y] == 255) != in;
                    for (q = 0; q < c; q++) {
                        int v = out[(size_t)c * (x + w * y) + q];
                        bad += in ? v != (int)ref->data[(size_t)c * ((x - 3) + w * (y + 2)) + q]
                                  : v != 9;
                    }
                }
            check(bad == 0, "%d channels, interp %d, %d columns: %d wrong values", c, k, w, bad);
            {
                er_warp_levels L;
                double S[9] = {2.5, 0, 0, 0, 2.5, 0, 0, 0, 1}; /* shrink by 2.5 */
                long valid;
                int samples = 0, wrong = 0;
                check(er_warp_levels_build(&L, ref, it, (const double[2]){2.5, 2.5},
                                           2, &err) == ER_OK, "levels");
                er_warp_prepare(ref, it, 2, &err);
                valid = er_warp_levels_to_bytes(&(er_warp_target){out, c, mask, w, h, 9, 2},
                                                &L, S, it, &samples);
                for (y = 0; y < h; y++)
                    for (x = 0; x < w; x++) {
                        int in = 2.5 * x <= w - 0.5 && 2.5 * y <= h - 0.5;
                        wrong += (mask[x + w * y] == 255) != in || (!in && out[(size_t)c * (x + w * y)] != 9);
                    }
                check(wrong == 0 && samples == 1 && valid == 240L * 16,
                      "levels (a uniform zoom-out: one level): %d wrong mask or fill values, "
                      "%d samples, %ld valid", wrong, samples, valid);
                er_warp_levels_free(&L);
            }
            er_image_delete(im);
            er_image_delete(ref);
            free(out);
            free(mask);
        }
}

/* A colour image resampled gives, byte for byte, its three channels
 * resampled as grey images: the colour kernels (three sums in the lanes of
 * one vector, er_warp.c) do each channel's operations in the grey kernels'
 * order; with and without the levels' anti-aliasing (a rotation with a
 * zoom-out), every interpolation. */
static void test_colour_is_three_greys(void)
{
    er_error err;
    const int w = 131, h = 57;
    const double Hinv[9] = {1.2 * 0.96, -1.2 * 0.28, 30.3, 1.2 * 0.28, 1.2 * 0.96, -12.7,
                            1e-4, -2e-4, 1};
    int k, aa;
    for (k = 0; k < 3; k++)
        for (aa = 0; aa < 2; aa++) {
            er_interp it = k == 0 ? ER_INTERP_BILINEAR : k == 1 ? ER_INTERP_BICUBIC : ER_INTERP_SPLINE;
            er_image *rgb = er_image_new(w, h, 3, &err), *g[3];
            unsigned char *out = malloc((size_t)w * h * 3), *go = malloc((size_t)w * h);
            er_warp_levels L, Lg;
            size_t i;
            int q, bad = 0;
            for (i = 0; i < (size_t)w * h * 3; i++) /* channels unlike each other */
                rgb->data[i] = (float)(((i * 40503u) >> (i % 3)) % 251) + 0.25f * (float)(i % 3);
            check(!aa || er_warp_levels_build(&L, rgb, it, (const double[2]){1.0, 1.6}, 2,
                                              &err) == ER_OK, "levels");
            er_warp_prepare(rgb, it, 2, &err);
            if (aa)
                er_warp_levels_to_bytes(&(er_warp_target){out, 3, NULL, w, h, 7, 2}, &L, Hinv,
                                        it, NULL);
            else
                er_warp_to_bytes(&(er_warp_target){out, 3, NULL, w, h, 7, 2}, rgb, Hinv, it, 0,
                                 NULL);
            for (q = 0; q < 3; q++) {
                g[q] = er_image_new(w, h, 1, &err);
                for (i = 0; i < (size_t)w * h; i++) /* the colour image before its prefilter */
                    g[q]->data[i] = (float)((((3 * i + q) * 40503u) >> ((3 * i + q) % 3)) % 251) +
                                    0.25f * (float)q;
                check(!aa || er_warp_levels_build(&Lg, g[q], it, (const double[2]){1.0, 1.6}, 2,
                                                  &err) == ER_OK, "levels");
                er_warp_prepare(g[q], it, 2, &err);
                if (aa)
                    er_warp_levels_to_bytes(&(er_warp_target){go, 1, NULL, w, h, 7, 2}, &Lg,
                                            Hinv, it, NULL);
                else
                    er_warp_to_bytes(&(er_warp_target){go, 1, NULL, w, h, 7, 2}, g[q], Hinv, it,
                                     0, NULL);
                for (i = 0; i < (size_t)w * h; i++)
                    bad += out[3 * i + q] != go[i];
                if (aa)
                    er_warp_levels_free(&Lg);
                er_image_delete(g[q]);
            }
            check(bad == 0, "interp %d, levels %d: the colour image differs from its channels "
                  "resampled alone in %d samples", k, aa, bad);
            if (aa)
                er_warp_levels_free(&L);
            er_image_delete(rgb);
            free(out);
            free(go);
        }
}

/* The choice of er_warp_levels_build: one level, blurred by the mean of
 * the blurs needed, for a nearly uniform zoom-out (by 1.30 to 1.31: 0.66
 * px, within 0.1 px; by 2.5: at the resolution of octave 1), the pyramid for
 * a wider range of scales; one sample per pixel with the single level, two
 * with the pyramid. */
static void test_level_choice(void)
{
    er_error err;
    er_image *im = er_image_new(64, 48, 1, &err);
    er_warp_levels L;
    unsigned char out[64 * 48];
    double S[9] = {1.3, 0, 0, 0, 1.3, 0, 0, 0, 1}, want = 0.8 * sqrt(1.3 * 1.3 - 1);
    int samples = 0, x;
    for (x = 0; x < 64 * 48; x++)
        im->data[x] = (float)(x % 7 * 30);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){1.3, 1.31},
                               1, &err) == ER_OK &&
              L.n == 2 && fabs(L.sigma1 - 0.5 * (want + 0.8 * sqrt(1.31 * 1.31 - 1))) < 1e-12,
          "one level: n %d, sigma %g", L.n, L.sigma1);
    er_warp_levels_to_bytes(&(er_warp_target){out, 1, NULL, 40, 30, 0, 1},
                            &L, S, ER_INTERP_BICUBIC, &samples);
    check(samples == 1, "one sample per pixel with one level: %d", samples);
    er_warp_levels_free(&L);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){1.3, 1.6},
                               1, &err) == ER_OK &&
              L.sigma1 == 0 && L.n == 3, "a wider range: the pyramid (n %d)", L.n);
    er_warp_levels_free(&L);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){2.5, 2.5},
                               1, &err) == ER_OK &&
              L.n == 2 && L.octave1 == 1 && L.level[1]->w == 32 &&
              fabs(L.sigma1 - 0.8 * sqrt(2.5 * 2.5 - 1)) < 1e-12,
          "a strong uniform shrink: one level at the resolution of octave 1");
    S[0] = S[4] = 2.5;
    samples = 0;
    er_warp_levels_to_bytes(&(er_warp_target){out, 1, NULL, 25, 19, 0, 1},
                            &L, S, ER_INTERP_BICUBIC, &samples);
    check(samples == 1, "one sample per pixel: %d", samples);
    er_warp_levels_free(&L);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){1.3, 2.5},
                               1, &err) == ER_OK &&
              L.sigma1 == 0 && L.n == 4, "a wide range of scales: the pyramid (n %d)", L.n);
    S[0] = 1.3;
    samples = 0;
    er_warp_levels_to_bytes(&(er_warp_target){out, 1, NULL, 40, 19, 0, 1},
                            &L, S, ER_INTERP_BICUBIC, &samples);
    check(samples == 2, "two samples per pixel: %d", samples);
    er_warp_levels_free(&L);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){0.5, 1.05},
                               1, &err) == ER_OK &&
              L.n == 1, "no shrink beyond 1.068: no level");
    er_warp_levels_free(&L);
    er_image_delete(im);
}

/* A map whose line at infinity crosses the output (z = 0 at x = 25) and
 * that shrinks without bound near it: the levels are built for the scale
 * range found, every pixel is either inside (mask 255, where H^-1 lands in
 * the image) or the fill; nothing undefined (the sanitizer suite runs it). */
static void test_horizon(void)
{
    er_error err;
    const int w = 64, h = 48;
    er_image *im = er_image_new(w, h, 3, &err);
    double Hi[9] = {40, 0, 0, 0, 40, 0, 1.6, 0, -40}, smin, smax;
    unsigned char out[64 * 48 * 3], mask[64 * 48];
    er_warp_levels L;
    int x, y, bad = 0, samples = 0;
    long valid;
    for (x = 0; x < w * h * 3; x++)
        im->data[x] = (float)(x % 255);
    er_warp_scale_range(Hi, w, h, &smin, &smax);
    check(er_warp_levels_build(&L, im, ER_INTERP_BICUBIC, (const double[2]){smin, smax},
                               2, &err) == ER_OK,
          "levels: %s", err.msg);
    valid = er_warp_levels_to_bytes(&(er_warp_target){out, 3, mask, w, h, 7, 2},
                                    &L, Hi, ER_INTERP_BICUBIC, &samples);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double z = Hi[6] * x + Hi[8], u = Hi[0] * x / z, v = Hi[4] * y / z;
            int in = z != 0 && u >= -0.5 && u <= w - 0.5 && v >= -0.5 && v <= h - 0.5;
            bad += (mask[x + w * y] == 255) != in;
            bad += !in && out[3 * (x + w * y)] != 7;
        }
    check(bad == 0 && valid > 0, "horizon: %d wrong pixels, %ld valid", bad, valid);
    er_warp_levels_free(&L);
    er_image_delete(im);
}

int main(void)
{
    er_error err;
    er_interp it[3] = {ER_INTERP_BILINEAR, ER_INTERP_BICUBIC, ER_INTERP_SPLINE};
    int k, x, y;
    for (k = 0; k < 3; k++) {
        er_image *im = er_image_new(W, H, 1, &err);
        unsigned char out[W * H], mask[W * H];
        double Hinv[9] = {1, 0, -3, 0, 1, 2, 0, 0, 1}; /* out(x, y) = in(x - 3, y + 2) */
        long valid;
        int bad = 0, worst = 0;
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++)
                im->data[x + W * y] = (float)((x * 7 + y * 13) % 256);
        er_image *ref = er_image_new(W, H, 1, &err);
        for (x = 0; x < W * H; x++)
            ref->data[x] = im->data[x];
        check(er_warp_prepare(im, it[k], 2, &err) == ER_OK, "%s", err.msg);
        valid = er_warp_to_bytes(&(er_warp_target){out, 1, mask, W, H, 7, 2},
                                 im, Hinv, it[k], 1, NULL);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                int in = x - 3 >= 0 && y + 2 < H;
                /* exact, the spline too (its prefilter matches the mirror) */
                if (in && abs(out[x + W * y] - (int)ref->data[(x - 3) + W * (y + 2)]) >
                              0)
                    bad++;
                if (!in && out[x + W * y] != 7)
                    bad++;
                if ((mask[x + W * y] == 255) != in)
                    bad++;
            }
        check(bad == 0 && valid == (long)(W - 3) * (H - 2), "interp %d: %d wrong pixels, %ld "
              "valid", k, bad, valid);
        /* half-pixel shift of a smooth image */
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++)
                ref->data[x + W * y] = (float)smooth(x, y);
        er_warp_prepare(ref, it[k], 1, &err);
        {
            double Hs[9] = {1, 0, 0.5, 0, 1, 0.25, 0, 0, 1};
            er_warp_to_bytes(&(er_warp_target){out, 1, NULL, W, H, 0, 1}, ref, Hs, it[k], 1, NULL);
            for (y = 4; y < H - 4; y++)
                for (x = 4; x < W - 4; x++) {
                    int d = abs(out[x + W * y] - (int)lround(smooth(x + 0.5, y + 0.25)));
                    worst = d > worst ? d : worst;
                }
            check(worst <= (k == 0 ? 2 : 1), "interp %d: half-pixel shift off by %d levels", k,
                  worst);
        }
        er_image_delete(im);
        er_image_delete(ref);
    }
    {   /* stripes of period 2 shrunk by 3 */
        er_image *im = er_image_new(3 * W, H, 1, &err);
        unsigned char out[W * H];
        double Hinv[9] = {3, 0, 1, 0, 1, 0, 0, 0, 1};
        int mn[2] = {255, 255}, mx[2] = {0, 0}, aa;
        for (y = 0; y < H; y++)
            for (x = 0; x < 3 * W; x++)
                im->data[x + 3 * W * y] = x % 2 ? 255.0f : 0.0f;
        for (aa = 0; aa < 2; aa++) {
            er_warp_to_bytes(&(er_warp_target){out, 1, NULL, W, H, 0, 1},
                             im, Hinv, ER_INTERP_BILINEAR, aa, NULL);
            for (x = 4; x < W - 4; x++) {
                mn[aa] = out[x + W * 20] < mn[aa] ? out[x + W * 20] : mn[aa];
                mx[aa] = out[x + W * 20] > mx[aa] ? out[x + W * 20] : mx[aa];
            }
        }
        check(mx[1] - mn[1] < 40, "anti-aliased stripes range %d..%d", mn[1], mx[1]);
        check(mx[0] - mn[0] > 200, "without anti-aliasing the stripes alias: %d..%d", mn[0],
              mx[0]);
        er_image_delete(im);
    }
    test_colour_is_three_greys();
    test_spline_threads();
    test_wide();
    test_level_choice();
    test_horizon();
    return check_report("test_warp");
}
