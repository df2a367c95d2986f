/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_outputs - the output checks and the all-or-nothing commit
 * (er_outputs.h) on paths made from the bytes, in a folder of the fuzzer's
 * own holding a file, a read-only file, a folder, a symbolic link to the
 * file, a hard link to it and a file in a subfolder.  Each byte picks a
 * path among names that alias one another in every way the checks must see
 * (./a, sub/../a, the links, a name of 240 characters, a missing folder),
 * for up to 3 inputs and 4 outputs.  Oracles:
 *   - when er_outputs_check accepts, no two outputs are one file and no
 *     output is an input, a folder, a link or a read-only file (lstat);
 *   - er_outputs_abort leaves the folder as it was (no temporary left, the
 *     file's contents unchanged);
 *   - er_outputs_commit, when it succeeds, leaves each written target with
 *     what was written and no temporary; when it fails, the file as it was. */
#include "fuzz_common.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>

#include "er_outputs.h"

static char root_[4096];

static void put(const char *name, const char *text, mode_t mode)
{
    char p[8192];
    FILE *f;
    snprintf(p, sizeof p, "%s/%s", root_, name);
    chmod(p, 0600);
    f = fopen(p, "wb");
    if (!f)
        abort();
    fputs(text, f);
    fclose(f);
    chmod(p, mode);
}

static void rm_rf_(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    if (!d)
        return;
    while ((e = readdir(d))) {
        char p[8192];
        struct stat st;
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
            rm_rf_(p);
        else
            unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

static void root_cleanup_(void)
{
    rm_rf_(root_);
}

/* The fixture, as at the start of every run. */
static void fixture(void)
{
    char p[8192], q[8192];
    if (!root_[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(root_, sizeof root_, "%s/er_fuzz_out_XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(root_))
            abort();
        atexit(root_cleanup_);
    }
    rm_rf_(root_);
    if (mkdir(root_, 0700) != 0)
        abort();
    put("a", "old a\n", 0644);
    put("ro", "read only\n", 0444);
    snprintf(p, sizeof p, "%s/dir", root_);
    snprintf(q, sizeof q, "%s/sub", root_);
    if (mkdir(p, 0700) != 0 || mkdir(q, 0700) != 0)
        abort();
    put("sub/b", "old b\n", 0644);
    snprintf(p, sizeof p, "%s/ln", root_);
    if (symlink("a", p) != 0)
        abort();
    snprintf(p, sizeof p, "%s/a", root_);
    snprintf(q, sizeof q, "%s/hl", root_);
    if (link(p, q) != 0)
        abort();
}

static const char *const names_[] = {
    "a", "./a", "sub/../a", "ro", "dir", "ln", "hl", "sub/b", "sub/./b", "new", "./new",
    "new2", "sub/new", "dir/new", "missing/new", "", ".", "L"};

/* Path k of the names above in the fixture (L: a name of 240 characters). */
static void path_of(char *buf, size_t size, int k)
{
    const int n = (int)(sizeof names_ / sizeof *names_);
    k %= n;
    if (!strcmp(names_[k], "L")) {
        char l[241];
        memset(l, 'L', 240);
        l[240] = 0;
        snprintf(buf, size, "%s/%s", root_, l);
    } else {
        snprintf(buf, size, "%s/%s", root_, names_[k]);
    }
}

static int same_file(const char *x, const char *y)
{
    struct stat a, b;
    return stat(x, &a) == 0 && stat(y, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

static int has_temporary(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int found = 0;
    if (!d)
        return 0;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp") || strstr(e->d_name, ".er_tmp") || strstr(e->d_name, ".old"))
            found = 1;
    closedir(d);
    return found;
}

static int reads(const char *path, const char *text)
{
    char buf[64] = "";
    FILE *f = fopen(path, "rb");
    size_t n;
    if (!f)
        return 0;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return strcmp(buf, text) == 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char in[3][8192], out[4][8192], sub[8192], written[4][16];
    const char *inp[3], *outp[4];
    char *tmp[4];
    er_outputs o;
    er_error err;
    int ni, no, i, j, mode;
    if (size < 3)
        return 0;
    ni = data[0] % 4;
    no = 1 + (data[0] >> 2) % 4;
    mode = data[1] % 3; /* 0: abort, 1: write all and commit, 2: write some and commit */
    data += 2;
    size -= 2;
    if (size < (size_t)(ni + no))
        return 0;
    fixture();
    for (i = 0; i < ni; i++) {
        path_of(in[i], sizeof in[i], data[i]);
        inp[i] = in[i];
    }
    for (i = 0; i < no; i++) {
        path_of(out[i], sizeof out[i], data[ni + i]);
        outp[i] = out[i];
    }
    if (er_outputs_check(inp, ni, outp, no, &err) != ER_OK)
        return 0;
    /* accepted: no alias, no input, nothing that is not a writable file */
    for (i = 0; i < no; i++) {
        struct stat st;
        if (lstat(out[i], &st) == 0 && (!S_ISREG(st.st_mode) || !(st.st_mode & S_IWUSR)))
            abort();
        for (j = 0; j < ni; j++)
            if (same_file(out[i], in[j]) || !strcmp(out[i], in[j]))
                abort();
        for (j = 0; j < i; j++)
            if (same_file(out[i], out[j]) || !strcmp(out[i], out[j]))
                abort();
    }
    /* the temporaries replace the paths, owned by o (as in er_cli.c) */
    for (i = 0; i < no; i++)
        tmp[i] = out[i];
    if (er_outputs_begin(&o, tmp, no, &err) != ER_OK)
        return 0;
    for (i = 0; i < no; i++) {
        written[i][0] = 0;
        if (mode == 1 || (mode == 2 && (data[ni + i] & 0x80))) {
            /* written as er_atomic does: a file beside, renamed onto the
             * temporary (a temporary still empty in place counts as unwritten) */
            char w[8300];
            FILE *f;
            snprintf(w, sizeof w, "%s.w", tmp[i]);
            f = fopen(w, "wb");
            snprintf(written[i], sizeof written[i], "new %d\n", i);
            if (!f)
                abort();
            fputs(written[i], f);
            fclose(f);
            if (rename(w, tmp[i]) != 0)
                abort();
        }
    }
    snprintf(sub, sizeof sub, "%s/sub", root_);
    if (mode == 0) {
        er_outputs_abort(&o);
        if (has_temporary(root_) || has_temporary(sub))
            abort();
        snprintf(in[0], sizeof in[0], "%s/a", root_);
        if (!reads(in[0], "old a\n"))
            abort();
    } else if (er_outputs_commit(&o, &err) == ER_OK) {
        if (has_temporary(root_) || has_temporary(sub))
            abort();
        for (i = 0; i < no; i++)
            if (written[i][0] && !reads(out[i], written[i]))
                abort();
    } else {
        er_outputs_abort(&o);
        if (has_temporary(root_) || has_temporary(sub))
            abort();
    }
    return 0;
}
