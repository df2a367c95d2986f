/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_constants.h - the numbers the library shares, each named once, with
 * its derivation or reference. */
#ifndef ER_CONSTANTS_H
#define ER_CONSTANTS_H

/* pi, to the 21 digits a double cannot exceed */
#define ER_PI 3.14159265358979323846

#endif
