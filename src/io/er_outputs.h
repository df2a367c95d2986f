/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_outputs.h - a program's set of output files, written all together or
 * not at all, and never over what the run must not replace.
 *
 * Before the work: the output paths are checked against the inputs and
 * against each other (the same file named twice is refused), and each
 * existing target must be a regular, writable file (not a directory, a
 * device, a symbolic link or a read-only file).  Each output is then given a
 * temporary name beside its target ("target.tmpXXXXXX"); the program writes
 * there (through er_atomic, as every writer of the project does).  At the
 * end, er_outputs_commit renames every written temporary onto its target
 * (signals blocked meanwhile), and er_outputs_abort removes them: a failed
 * run removes only its own temporary files and leaves every existing file
 * as it was.
 *
 * Signals: SIGINT, SIGTERM, SIGHUP and SIGPIPE remove every temporary file
 * registered (er_cleanup_*: er_atomic's and these) before the process dies.
 * That registry is the project's only global state: a signal handler can
 * reach nothing else.
 */
#ifndef ER_OUTPUTS_H
#define ER_OUTPUTS_H

#include <sys/types.h>

#include "er_error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ER_OUTPUTS_MAX 32 /* rectify_pair --method all: 24 */

typedef struct {
    int n;
    char *target[ER_OUTPUTS_MAX];  /* the paths the user named */
    char *tmp[ER_OUTPUTS_MAX];     /* where the program writes */
    unsigned long ino[ER_OUTPUTS_MAX], dev[ER_OUTPUTS_MAX]; /* the empty temporary */
} er_outputs;

/* Refuse (ER_ERR_USAGE-free ER_ERR with a message) an output equal to an
 * input or to another output, or whose existing target is not a regular
 * writable file.  NULL entries are skipped. */
int er_outputs_check(const char *const *inputs, int ni, const char *const *outputs, int no,
                     er_error *err);

/* Give each of the n paths (NULL entries skipped) a temporary name, which
 * replaces paths[k]; the targets are kept in o.  On failure nothing is left. */
int er_outputs_begin(er_outputs *o, char **paths, int n, er_error *err);

/* Rename every temporary that was written onto its target; remove those that
 * were not (a target is never replaced by an empty placeholder).  All or
 * nothing: when a rename fails, the targets already replaced get their old
 * files back (kept as hard links until the end) and new ones are removed.
 * A replaced file keeps its mode; a new one has 0666 less the umask. */
int er_outputs_commit(er_outputs *o, er_error *err);

/* The name of a temporary file for path into buf (size >= strlen(path) +
 * 16), a mkstemp pattern beside it: path + ".tmpXXXXXX", or, when its last
 * component is longer than ER_TEMP_BASE_MAX (a temporary of a temporary must
 * stay within NAME_MAX, 255), the folder's ".er_tmpXXXXXX".  A run killed
 * by SIGKILL leaves them behind: the next run writing the same target
 * removes those of the first kind older than a minute. */
#define ER_TEMP_BASE_MAX 200
void er_temp_name(char *buf, size_t size, const char *path);

/* The mode a new file at target gets: the mode of the file there, or 0666
 * less the umask. */
mode_t er_output_mode(const char *target);

/* Remove every temporary; the targets are untouched. */
void er_outputs_abort(er_outputs *o);

/* In a message, the temporary names replaced by their targets. */
void er_outputs_explain(const er_outputs *o, char *msg, size_t size);

/* The registry of temporary files removed on a fatal signal. */
void er_cleanup_install(void);
void er_cleanup_add(const char *path);
void er_cleanup_remove(const char *path);

/* mkstemp(tmpl) and er_cleanup_add of the name it made, with the signals
 * blocked in between: a signal can no longer find the file created and not
 * yet registered (a temporary left behind).  Returns mkstemp's descriptor. */
int er_cleanup_mkstemp(char *tmpl);

#ifdef __cplusplus
}
#endif

#endif
