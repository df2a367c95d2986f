/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_features.c - see er_features.h */
#include "er_features.h"

#include <stdlib.h>

void er_features_delete(er_features *f)
{
    if (f) {
        free(f->kp);
        free(f->desc);
        free(f);
    }
}
