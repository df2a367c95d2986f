/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_metrics - distortion figures of known maps: the identity is perfect;
 * a horizontal stretch by 2 keeps orthogonality, doubles the midline length
 * ratio and the area, and is reported as a distortion; a shear of 10 degrees
 * gives orthogonality 80 and a warning; the area term of a uniform scale s is
 * (s^2 - 1)^2; a map sending a corner to infinity is refused. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "er_metrics.h"

int main(void)
{
    er_metrics m;
    char msg[256];
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, S[9] = {2, 0, 0, 0, 1, 0, 0, 0, 1};
    const double Z[9] = {1.5, 0, 0, 0, 1.5, 0, 0, 0, 1}, P[9] = {1, 0, 0, 0, 1, 0, -0.01, 0, 1};
    double t = tan(10 * 3.14159265358979323846 / 180), Sh[9] = {1, t, 0, 0, 1, 0, 0, 0, 1};
    check(er_metrics_compute(&m, I, 640, 480), "identity");
    check(fabs(m.orthogonality_deg - 90) < 1e-9 && fabs(m.aspect_ratio - 1) < 1e-12 &&
          fabs(m.area_ratio - 1) < 1e-12 && m.projective == 0 && fabs(m.area_term) < 1e-12 &&
          fabs(m.midline_length_ratio - 1) < 1e-12, "identity figures");
    check(er_metrics_distortion(msg, sizeof msg, &m, 0) == 0 && msg[0] == 0, "identity: %s", msg);
    check(er_metrics_compute(&m, S, 640, 480), "stretch");
    check(fabs(m.orthogonality_deg - 90) < 1e-9 && fabs(m.midline_length_ratio - 2) < 1e-12 &&
          fabs(m.area_ratio - 2) < 1e-12, "stretch: %g %g", m.midline_length_ratio,
          m.area_ratio);
    check(er_metrics_distortion(msg, sizeof msg, &m, 1) == 1 && strstr(msg, "image 1"),
          "stretch not reported: %s", msg);
    check(er_metrics_compute(&m, Sh, 640, 480), "shear");
    check(fabs(m.orthogonality_deg - 80) < 1e-6 || fabs(m.orthogonality_deg - 100) < 1e-6,
          "shear of 10 degrees: %g", m.orthogonality_deg);
    check(er_metrics_distortion(msg, sizeof msg, &m, 0) >= 1 && strstr(msg, "sheared"),
          "shear not reported: %s", msg);
    check(er_metrics_compute(&m, Z, 640, 480), "zoom");
    check(fabs(m.area_term - (2.25 - 1) * (2.25 - 1)) < 1e-9, "area term %g", m.area_term);
    check(!er_metrics_compute(&m, P, 640, 480), "the line x = 100 at infinity accepted");
    {
        const double Pf[9] = {1, 0, 0, 0, 1, 0, 1e-3, 0, 1};
        check(er_metrics_compute(&m, Pf, 640, 480) && m.projective > 0, "projective %g",
              m.projective);
    }
    return check_report("test_metrics");
}
