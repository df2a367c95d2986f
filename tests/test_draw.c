/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_draw - the canvas: rows set from float samples (grey replicated,
 * clamped); a horizontal line at y = 10 colours row 10 and leaves row 20; an
 * anti-aliased line between rows splits its weight; a cross is centred;
 * match crosses at the side asked, through H, green for the inliers, red for
 * the others, none for a point H sends to infinity. */
#include <string.h>

#include "check.h"
#include "er_draw.h"

static const unsigned char red[3] = {255, 0, 0};

int main(void)
{
    er_error err;
    er_canvas *cv = er_canvas_new(40, 30, &err);
    float row[40];
    int x, y;
    check(cv != NULL, "%s", err.msg);
    for (x = 0; x < 40; x++)
        row[x] = (float)(x * 10 - 50);
    for (y = 0; y < 30; y++)
        er_canvas_set_row(cv, y, row, 1);
    check(cv->rgb[0] == 0 && cv->rgb[3 * 10] == 50 && cv->rgb[3 * 10 + 2] == 50 &&
          cv->rgb[3 * 39] == 255, "grey row: %d %d %d", cv->rgb[0], cv->rgb[30], cv->rgb[117]);
    er_canvas_line(cv, -1, 10, 40, 10, red);
    for (x = 2; x < 38; x++) {
        const unsigned char *p = cv->rgb + 3 * (40 * 10 + x);
        check(p[0] == 255 && p[1] == 0 && p[2] == 0, "row 10, x %d: %d %d %d", x, p[0], p[1],
              p[2]);
    }
    check(cv->rgb[3 * (40 * 20 + 20) + 1] == cv->rgb[3 * (40 * 20 + 20)], "row 20 touched");
    memset(cv->rgb, 0, 3 * 40 * 30);
    er_canvas_line(cv, -1, 15.5, 40, 15.5, red);  /* between rows 15 and 16 */
    check(cv->rgb[3 * (40 * 15 + 20)] > 100 && cv->rgb[3 * (40 * 15 + 20)] < 155 &&
          cv->rgb[3 * (40 * 16 + 20)] > 100 && cv->rgb[3 * (40 * 16 + 20)] < 155,
          "half weights: %d %d", cv->rgb[3 * (40 * 15 + 20)], cv->rgb[3 * (40 * 16 + 20)]);
    memset(cv->rgb, 0, 3 * 40 * 30);
    er_canvas_cross(cv, 20, 12, 3, red);
    check(cv->rgb[3 * (40 * 12 + 20)] == 255 || cv->rgb[3 * (40 * 12 + 23)] == 255 ||
          cv->rgb[3 * (40 * 15 + 23)] == 255, "cross not drawn at its centre");
    check(cv->rgb[3 * (40 * 2 + 5)] == 0, "cross far from its centre");
    {
        /* H: a shift by (+2, +1); the third match goes to infinity (z = 0
         * at x = 30 for H[6] = -1/30) */
        const er_match m[3] = {{5, 6, 10, 8}, {30, 20, 25, 22}, {1, 1, 30, 3}};
        const double H[9] = {1, 0, 2, 0, 1, 1, 0, 0, 1};
        const double Hinf[9] = {1, 0, 0, 0, 1, 0, -1.0 / 30, 0, 1};
        const unsigned char *p;
        memset(cv->rgb, 0, 3 * 40 * 30);
        er_canvas_matches(cv, H, &(const er_match_list){m, 2}, &(const er_match_list){m, 1}, 1,
                          2); /* side 1, inlier: the first */
        p = cv->rgb + 3 * (40 * 9 + 12);
        check(p[0] == 0 && p[1] == 255, "inlier at (12, 9): %d %d", p[0], p[1]);
        p = cv->rgb + 3 * (40 * 23 + 27);
        check(p[0] == 255 && p[1] == 0, "outlier at (27, 23): %d %d", p[0], p[1]);
        check(cv->rgb[3 * (40 * 7 + 7) + 1] == 0, "side 0 drawn");
        memset(cv->rgb, 0, 3 * 40 * 30);
        er_canvas_matches(cv, NULL, &(const er_match_list){m, 1}, NULL, 0,
                          2); /* one list: green, as is */
        check(cv->rgb[3 * (40 * 6 + 5) + 1] == 255, "match at (5, 6) not green");
        memset(cv->rgb, 0, 3 * 40 * 30);
        er_canvas_matches(cv, Hinf, &(const er_match_list){m + 2, 1}, NULL, 1, 2);
        for (x = 0; x < 3 * 40 * 30; x++)
            check(cv->rgb[x] == 0, "a point at infinity drawn (byte %d)", x);
    }
    er_canvas_delete(cv);
    return check_report("test_draw");
}
