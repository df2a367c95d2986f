/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_draw - the canvas: rows set from float samples (grey replicated,
 * clamped); a horizontal line at y = 10 colours row 10 and leaves row 20; an
 * anti-aliased line between rows splits its weight; a cross is centred. */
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
    er_canvas_delete(cv);
    return check_report("test_draw");
}
