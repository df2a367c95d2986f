/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_outputs.c - see er_outputs.h */
#define _XOPEN_SOURCE 700
#include "er_outputs.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- the signal-time registry: fixed storage, async-signal-safe reads */

#define CLEANUP_MAX 64
#define CLEANUP_LEN 4096
static char cleanup_path[CLEANUP_MAX][CLEANUP_LEN];
static volatile sig_atomic_t cleanup_used[CLEANUP_MAX];

static void on_signal(int sig)
{
    int i;
    for (i = 0; i < CLEANUP_MAX; i++)
        if (cleanup_used[i])
            unlink(cleanup_path[i]);
    signal(sig, SIG_DFL);
    raise(sig);
}

void er_cleanup_install(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
    size_t i;
    for (i = 0; i < sizeof sigs / sizeof *sigs; i++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(sigs[i], &sa, NULL);
    }
}

void er_cleanup_add(const char *path)
{
    int i;
    if (strlen(path) >= CLEANUP_LEN)
        return;
    for (i = 0; i < CLEANUP_MAX; i++)
        if (!cleanup_used[i]) {
            strcpy(cleanup_path[i], path);
            cleanup_used[i] = 1;
            return;
        }
}

void er_cleanup_remove(const char *path)
{
    int i;
    for (i = 0; i < CLEANUP_MAX; i++)
        if (cleanup_used[i] && strcmp(cleanup_path[i], path) == 0) {
            cleanup_used[i] = 0;
            return;
        }
}

int er_cleanup_mkstemp(char *tmpl)
{
    sigset_t all, old;
    int fd;
    sigfillset(&all);
    sigprocmask(SIG_BLOCK, &all, &old);
    fd = mkstemp(tmpl);
    if (fd >= 0)
        er_cleanup_add(tmpl);
    sigprocmask(SIG_SETMASK, &old, NULL);
    return fd;
}

/* ---- checks */

/* The folder of path into dir (size bytes; "." without one); returns its
 * last component. */
static const char *split_dir(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 0;
    if (!slash)
        snprintf(dir, size, ".");
    else if (n == 0)
        snprintf(dir, size, "/");
    else
        snprintf(dir, size, "%.*s", (int)(n < size ? n : size - 1), path);
    return slash ? slash + 1 : path;
}

/* Whether a and b name the same file: the same inode when both exist, else
 * the same folder (its inode: ./a, sub/../a and a are one) and name. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    char da[4096], db[4096];
    const char *na, *nb;
    if (strcmp(a, b) == 0)
        return 1;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    na = split_dir(a, da, sizeof da);
    nb = split_dir(b, db, sizeof db);
    return strcmp(na, nb) == 0 && stat(da, &sa) == 0 && stat(db, &sb) == 0 &&
           sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* Whether rename() may put a new file at path: its folder writable, and in
 * a sticky folder (/tmp) an existing file ours or the folder ours. */
static int replaceable(const char *path, const struct stat *st, int exists)
{
    char dir[4096];
    struct stat sd;
    split_dir(path, dir, sizeof dir);
    if (stat(dir, &sd) != 0 || access(dir, W_OK | X_OK) != 0)
        return 0;
    return !exists || !(sd.st_mode & S_ISVTX) || geteuid() == 0 ||
           st->st_uid == geteuid() || sd.st_uid == geteuid();
}

int er_outputs_check(const char *const *inputs, int ni, const char *const *outputs, int no,
                     er_error *err)
{
    int i, j;
    for (i = 0; i < no; i++) {
        struct stat st;
        if (!outputs[i])
            continue;
        if (!*outputs[i])
            return er_fail(err, ER_ERR, "empty output file name");
        for (j = 0; j < ni; j++)
            if (inputs[j] && same_file(outputs[i], inputs[j]))
                return er_fail(err, ER_ERR, "refusing to overwrite the input %s with an output",
                               inputs[j]);
        for (j = 0; j < i; j++)
            if (outputs[j] && same_file(outputs[i], outputs[j]))
                return er_fail(err, ER_ERR, "%s is named for two outputs", outputs[i]);
        if (lstat(outputs[i], &st) == 0) {
            if (S_ISLNK(st.st_mode))
                return er_fail(err, ER_ERR, "refusing to replace %s: a symbolic link",
                               outputs[i]);
            if (!S_ISREG(st.st_mode))
                return er_fail(err, ER_ERR, "refusing to replace %s: not a regular file",
                               outputs[i]);
            if (!(st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) || access(outputs[i], W_OK) != 0)
                return er_fail(err, ER_ERR, "refusing to replace %s: the file is read-only",
                               outputs[i]);
            if (!replaceable(outputs[i], &st, 1))
                return er_fail(err, ER_ERR, "cannot replace %s: its folder does not allow it "
                               "(not writable, or sticky and the file another user's)",
                               outputs[i]);
        } else if (!replaceable(outputs[i], &st, 0)) {
            return er_fail(err, ER_ERR, "cannot write %s: its folder is not writable",
                           outputs[i]);
        }
    }
    return ER_OK;
}

/* ---- temporary names */

void er_temp_name(char *buf, size_t size, const char *path)
{
    char dir[4096];
    const char *base = split_dir(path, dir, sizeof dir);
    if (strlen(base) <= ER_TEMP_BASE_MAX)
        snprintf(buf, size, "%s.tmpXXXXXX", path);
    else /* a long name: the folder's, short (NAME_MAX is 255) */
        snprintf(buf, size, "%s/.er_tmpXXXXXX", dir);
}

/* Whether name is base + ".tmp" or ".old" + 6 letters or digits (mkstemp's),
 * once or twice (a writer's temporary of a temporary). */
static int own_temp(const char *name, const char *base)
{
    size_t n = strlen(base);
    int k, round;
    if (strncmp(name, base, n) != 0)
        return 0;
    name += n;
    for (round = 0; round < 2 && *name; round++) {
        if (strncmp(name, ".tmp", 4) != 0 && strncmp(name, ".old", 4) != 0)
            return 0;
        for (k = 4; k < 10; k++)
            if (!isalnum((unsigned char)name[k]))
                return 0;
        name += 10;
    }
    return round > 0 && *name == 0;
}

/* The temporaries a killed run (SIGKILL: no handler) left beside target:
 * ours by their exact pattern, regular files of this user, untouched for a
 * minute (a run still writing them is not robbed). */
static void remove_stale(const char *target)
{
    char dir[4096], path[8192];
    const char *base = split_dir(target, dir, sizeof dir);
    DIR *d = opendir(dir);
    struct dirent *e;
    const time_t now = time(NULL);
    if (!d || !*base)
        goto done;
    while ((e = readdir(d)) != NULL) {
        struct stat st;
        if (!own_temp(e->d_name, base))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid() &&
            st.st_mtime < now - 60)
            unlink(path);
    }
done:
    if (d)
        closedir(d);
}

/* ---- the set */

int er_outputs_begin(er_outputs *o, char **paths, int n, er_error *err)
{
    int k;
    o->n = 0;
    if (n > ER_OUTPUTS_MAX)
        return er_fail(err, ER_ERR, "too many output files (%d)", n);
    for (k = 0; k < n; k++) {
        size_t len;
        struct stat st;
        int fd;
        o->target[k] = o->tmp[k] = NULL;
        o->n = k + 1;
        if (!paths[k])
            continue;
        len = strlen(paths[k]);
        o->target[k] = malloc(len + 1);
        o->tmp[k] = malloc(len + 16);
        if (!o->target[k] || !o->tmp[k]) {
            er_outputs_abort(o);
            return er_fail(err, ER_ERR_ALLOC, "out of memory");
        }
        memcpy(o->target[k], paths[k], len + 1);
        remove_stale(paths[k]);
        er_temp_name(o->tmp[k], len + 16, paths[k]);
        fd = er_cleanup_mkstemp(o->tmp[k]);
        if (fd < 0) {
            int e = errno;
            free(o->tmp[k]);
            o->tmp[k] = NULL;
            er_outputs_abort(o);
            return er_fail(err, ER_ERR_IO, "cannot write %s: %s", paths[k], strerror(e));
        }
        fstat(fd, &st);
        o->ino[k] = (unsigned long)st.st_ino;
        o->dev[k] = (unsigned long)st.st_dev;
        close(fd);
        paths[k] = o->tmp[k];
    }
    return ER_OK;
}

static void release(er_outputs *o, int k)
{
    er_cleanup_remove(o->tmp[k]);
    free(o->tmp[k]);
    free(o->target[k]);
    o->tmp[k] = o->target[k] = NULL;
}

mode_t er_output_mode(const char *target)
{
    struct stat st;
    mode_t mask;
    if (stat(target, &st) == 0 && S_ISREG(st.st_mode))
        return st.st_mode & 07777;
    mask = umask(0); /* read it (no call only reads it) and put it back */
    umask(mask);
    return 0666 & ~mask;
}

/* All or nothing: every existing target is first kept under a second name
 * (a hard link: no copy), then the renames; should one fail, the targets
 * already replaced get their old files back and the new ones are removed.
 * Each new file takes the mode of the file it replaces, or 0666 less the
 * umask. */
int er_outputs_commit(er_outputs *o, er_error *err)
{
    sigset_t all, old;
    char *keep[ER_OUTPUTS_MAX] = {NULL};
    int k, done = 0, r = ER_OK, write[ER_OUTPUTS_MAX];
    sigfillset(&all);
    sigprocmask(SIG_BLOCK, &all, &old);
    for (k = 0; k < o->n; k++) {
        struct stat st;
        write[k] = o->tmp[k] && stat(o->tmp[k], &st) == 0 &&
                   !((unsigned long)st.st_ino == o->ino[k] &&
                     (unsigned long)st.st_dev == o->dev[k]); /* else never written */
        if (!write[k])
            continue;
        chmod(o->tmp[k], er_output_mode(o->target[k]));
        if (r == ER_OK && lstat(o->target[k], &st) == 0) {
            size_t len = strlen(o->target[k]) + 16;
            int fd;
            keep[k] = malloc(len);
            if (keep[k]) {
                er_temp_name(keep[k], len, o->target[k]);
                memcpy(keep[k] + strlen(keep[k]) - 9, "old", 3); /* .tmp -> .old: kept */
            }
            if (!keep[k] || (fd = mkstemp(keep[k])) < 0) {
                r = er_fail(err, ER_ERR_IO, "cannot write %s: %s", o->target[k],
                            keep[k] ? strerror(errno) : "out of memory");
                free(keep[k]);
                keep[k] = NULL;
                continue;
            }
            close(fd);
            er_cleanup_add(keep[k]);
            if (unlink(keep[k]) != 0 || link(o->target[k], keep[k]) != 0) {
                r = er_fail(err, ER_ERR_IO, "cannot write %s: %s", o->target[k],
                            strerror(errno));
                er_cleanup_remove(keep[k]);
                free(keep[k]);
                keep[k] = NULL;
            }
        }
    }
    for (k = 0; r == ER_OK && k < o->n; k++) {
        if (write[k] && rename(o->tmp[k], o->target[k]) != 0)
            r = er_fail(err, ER_ERR_IO, "cannot write %s: %s", o->target[k], strerror(errno));
        else
            done = k + 1;
    }
    for (k = 0; k < o->n; k++) {
        if (r != ER_OK && write[k] && k < done) { /* undo: the old file back, or none */
            if (keep[k])
                rename(keep[k], o->target[k]);
            else
                unlink(o->target[k]);
        }
        if (keep[k]) {
            unlink(keep[k]); /* after a success; a no-op once renamed back */
            er_cleanup_remove(keep[k]);
            free(keep[k]);
        }
        if (o->tmp[k]) {
            unlink(o->tmp[k]); /* not renamed: gone */
            release(o, k);
        }
    }
    o->n = 0;
    sigprocmask(SIG_SETMASK, &old, NULL);
    return r;
}

void er_outputs_abort(er_outputs *o)
{
    int k;
    for (k = 0; k < o->n; k++)
        if (o->tmp[k]) {
            unlink(o->tmp[k]);
            release(o, k);
        } else {
            free(o->target[k]);
            o->target[k] = NULL;
        }
    o->n = 0;
}

void er_outputs_explain(const er_outputs *o, char *msg, size_t size)
{
    int k;
    for (k = 0; k < o->n; k++) {
        char *p;
        if (!o->tmp[k])
            continue;
        while ((p = strstr(msg, o->tmp[k])) != NULL) {
            size_t lt = strlen(o->tmp[k]), lg = strlen(o->target[k]), rest = strlen(p + lt);
            if ((size_t)(p - msg) + lg + rest + 1 > size)
                break;
            memmove(p + lg, p + lt, rest + 1);
            memcpy(p, o->target[k], lg);
        }
    }
}
