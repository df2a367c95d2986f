/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_cli.c - see er_cli.h */
#define _POSIX_C_SOURCE 200809L /* getppid */
#include "er_cli.h"
#include "er_outputs.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

static int parse_int(int *out, const char *s, const er_opt *o, er_error *err)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end || errno)
        return er_fail(err, ER_ERR, "--%s: '%s' is not an integer", o->name, s);
    if ((double)v < o->min || (double)v > o->max)
        return er_fail(err, ER_ERR, "--%s: %ld is out of range [%g, %g]", o->name,
                       v, o->min, o->max);
    *out = (int)v;
    return ER_OK;
}

static int set_value(const er_opt *o, const char *s, const char *s2,
                     er_error *err)
{
    switch (o->type) {
    case ER_OPT_FLAG:
        *(int *)o->value = s ? atoi(s) != 0 : 1;
        return ER_OK;
    case ER_OPT_INT:
        return parse_int((int *)o->value, s, o, err);
    case ER_OPT_INT2:
        if (parse_int((int *)o->value, s, o, err) != ER_OK)
            return ER_ERR;
        return parse_int((int *)o->value + 1, s2, o, err);
    case ER_OPT_DOUBLE: {
        char *end;
        double v = strtod(s, &end);
        if (end == s || *end || !isfinite(v))
            return er_fail(err, ER_ERR, "--%s: '%s' is not a number", o->name, s);
        if (v < o->min || v > o->max)
            return er_fail(err, ER_ERR, "--%s: %g is out of range [%g, %g]",
                           o->name, v, o->min, o->max);
        *(double *)o->value = v;
        return ER_OK;
    }
    case ER_OPT_STRING:
        *(const char **)o->value = s;
        return ER_OK;
    case ER_OPT_CHOICE: {
        const char *c = o->choices;
        size_t n = strlen(s);
        while (c && *c) {
            const char *bar = strchr(c, '|');
            size_t len = bar ? (size_t)(bar - c) : strlen(c);
            if (len == n && strncmp(c, s, n) == 0) {
                *(const char **)o->value = s;
                return ER_OK;
            }
            c = bar ? bar + 1 : NULL;
        }
        return er_fail(err, ER_ERR, "--%s: '%s' is not one of %s", o->name, s,
                       o->choices);
    }
    }
    return ER_ERR;
}

int er_cli_parse(const er_cli *cli, int argc, char **argv, char **pos, int *npos,
                 er_error *err)
{
    int i, k, only_pos = 0;
    *npos = 0;
    for (k = 0; k < cli->nopts; k++) {
        const er_opt *o = &cli->opts[k];
        if (o->type == ER_OPT_FLAG)
            *(int *)o->value = 0;
        else if ((o->type == ER_OPT_STRING || o->type == ER_OPT_CHOICE) && !o->def)
            *(const char **)o->value = NULL;
        else if (o->def) {
            if (o->type == ER_OPT_INT2) {
                int a = 0, b = 0;
                sscanf(o->def, "%d %d", &a, &b);
                ((int *)o->value)[0] = a;
                ((int *)o->value)[1] = b;
            } else if (o->type == ER_OPT_CHOICE || o->type == ER_OPT_STRING) {
                *(const char **)o->value = o->def;
            } else if (set_value(o, o->def, NULL, err) != ER_OK) {
                return ER_ERR;
            }
        }
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *eq;
        size_t len;
        const er_opt *o = NULL;
        if (only_pos || a[0] != '-' || a[1] != '-') {
            if (!only_pos && a[0] == '-' && a[1] != '\0')
                return er_fail(err, ER_ERR, "unknown option '%s'", a);
            pos[(*npos)++] = argv[i];
            continue;
        }
        if (a[2] == '\0') {
            only_pos = 1;
            continue;
        }
        if (strcmp(a, "--help-options") == 0)
            return 2;
        if (strcmp(a, "--help") == 0)
            return 1;
        eq = strchr(a + 2, '=');
        len = eq ? (size_t)(eq - a - 2) : strlen(a + 2);
        for (k = 0; k < cli->nopts; k++)
            if (strlen(cli->opts[k].name) == len &&
                strncmp(cli->opts[k].name, a + 2, len) == 0)
                o = &cli->opts[k];
        if (!o)
            return er_fail(err, ER_ERR, "unknown option '%s'", a);
        if (o->type == ER_OPT_FLAG) {
            if (eq)
                return er_fail(err, ER_ERR, "--%s takes no value", o->name);
            set_value(o, NULL, NULL, err);
        } else if (o->type == ER_OPT_INT2) {
            if (eq || i + 2 >= argc)
                return er_fail(err, ER_ERR, "--%s needs two values %s", o->name,
                               o->metavar);
            if (set_value(o, argv[i + 1], argv[i + 2], err) != ER_OK)
                return ER_ERR;
            i += 2;
        } else {
            const char *v = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v)
                return er_fail(err, ER_ERR, "--%s needs a value", o->name);
            if (set_value(o, v, NULL, err) != ER_OK)
                return ER_ERR;
        }
    }
    if (*npos < cli->npos_min || *npos > cli->npos_max)
        return er_fail(err, ER_ERR, "expected %s%d file argument%s, got %d",
                       cli->npos_min == cli->npos_max ? "" : "at least ",
                       cli->npos_min, cli->npos_min == 1 ? "" : "s", *npos);
    return ER_OK;
}

/* "stdout keys:" and the declared keys, wrapped at 80 columns. */
static void print_keys(FILE *f, const char *keys)
{
    const char *p = keys;
    int col = 14;
    fprintf(f, "stdout keys:");
    while (*p) {
        int n = 0;
        while (*p == ' ')
            p++;
        while (p[n] && p[n] != ' ')
            n++;
        if (!n)
            break;
        if (col + n + 2 > 80) {
            fprintf(f, "\n ");
            col = 1;
        }
        fprintf(f, " %.*s=", n, p);
        col += n + 2;
        p += n;
    }
    fprintf(f, "\n");
}

void er_cli_usage(const er_cli *cli, FILE *f)
{
    int k;
    fprintf(f, "usage: %s [options] %s\n  %s\n", cli->prog, cli->synopsis,
            cli->purpose);
    if (cli->files)
        fprintf(f, "files:\n%s", cli->files);
    if (cli->keys)
        print_keys(f, cli->keys);
    fprintf(f, "options:\n");
    for (k = 0; k < cli->nopts; k++) {
        const er_opt *o = &cli->opts[k];
        char head[64];
        if (o->type == ER_OPT_FLAG)
            snprintf(head, sizeof head, "--%s", o->name);
        else
            snprintf(head, sizeof head, "--%s %s", o->name,
                     o->type == ER_OPT_CHOICE ? o->choices : o->metavar);
        fprintf(f, "  %-26s %s", head, o->help);
        if (o->def && o->type != ER_OPT_FLAG)
            fprintf(f, " (default %s)", o->def);
        fprintf(f, "\n");
    }
    fprintf(f, "  %-26s %s\n", "--help", "print this text and exit");
}

/* Parse; on --help (exit 0) or a usage error (exit 2), print and return 1. */
static int cli_main(const er_cli *cli, int argc, char **argv, char **pos, int *npos,
                    int *exit_code)
{
    er_error err;
    int r;
    er_error_clear(&err);
    r = er_cli_parse(cli, argc, argv, pos, npos, &err);
    if (r == 2) {
        er_cli_options(cli, stdout);
        *exit_code = 0;
        return 1;
    }
    if (r == 1) {
        er_cli_usage(cli, stdout);
        *exit_code = 0;
        return 1;
    }
    if (r != ER_OK) {
        fprintf(stderr, "%s: %s\n", cli->prog, err.msg);
        er_cli_usage(cli, stderr);
        *exit_code = 2;
        return 1;
    }
    return 0;
}

/* The file arguments of a parsed command line: inputs and outputs (their
 * addresses, so that outputs can be redirected to temporary names). */
static void file_args(const er_cli *cli, char **pos, int npos, const char **in, int *ni,
                      char ***out, int *no)
{
    int k;
    const char *roles = cli->roles;
    *ni = *no = 0;
    /* "iiiio|iiiiio": the alternative of npos letters, else the first */
    for (k = 0; roles && cli->roles[k]; k++)
        if ((k == 0 || cli->roles[k - 1] == '|') &&
            (int)strcspn(cli->roles + k, "|") == npos)
            roles = cli->roles + k;
    for (k = 0; roles && k < npos && roles[k] && roles[k] != '|'; k++) {
        if (roles[k] == 'i')
            in[(*ni)++] = pos[k];
        else if (roles[k] == 'o')
            out[(*no)++] = &pos[k];
    }
    for (k = 0; k < cli->nopts; k++) {
        const er_opt *o = &cli->opts[k];
        char **v = (char **)o->value;
        if (o->type != ER_OPT_STRING || !*v)
            continue;
        if (o->file == 'i')
            in[(*ni)++] = *v;
        else if (o->file == 'o')
            out[(*no)++] = v;
    }
}

/* With ER_DIE_WITH_PARENT=1 in the environment (the demo's executables),
 * the program gets SIGTERM when its parent dies (Linux): a demo killed by
 * SIGKILL leaves no executable writing into its folder. */
static void die_with_parent(void)
{
#ifdef __linux__
    const char *v = getenv("ER_DIE_WITH_PARENT");
    if (v && strcmp(v, "1") == 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() == 1) /* the parent died before: now adopted by init */
            raise(SIGTERM);
    }
#endif
}

int er_cli_run(const er_cli *cli, int argc, char **argv, er_cli_body body, void *ctx)
{
    er_error err;
    er_outputs outs;
    int npos, code, ni, no, k;
    char **pos = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *pos);
    const char *in[ER_OUTPUTS_MAX], *outname[ER_OUTPUTS_MAX];
    char **out[ER_OUTPUTS_MAX], *tmp[ER_OUTPUTS_MAX];
    if (!pos) {
        fprintf(stderr, "%s: out of memory\n", cli->prog);
        return 1;
    }
    if (cli_main(cli, argc, argv, pos, &npos, &code)) {
        free(pos);
        return code;
    }
    er_error_clear(&err);
    er_cleanup_install();
    die_with_parent();
    file_args(cli, pos, npos, in, &ni, out, &no);
    for (k = 0; k < no; k++)
        outname[k] = tmp[k] = *out[k];
    code = er_outputs_check(in, ni, outname, no, &err);
    if (code == ER_OK)
        code = er_outputs_begin(&outs, tmp, no, &err);
    if (code == ER_OK) {
        for (k = 0; k < no; k++)
            *out[k] = tmp[k];
        code = body(pos, npos, ctx, &err);
        /* the figures printed are an output too: a full or closed standard
         * output fails the run before the files are committed */
        if (code == ER_OK && (fflush(stdout) != 0 || ferror(stdout))) {
            code = er_fail(&err, ER_ERR_IO, "cannot write the standard output (%s)",
                           errno ? strerror(errno) : "write error");
            er_outputs_abort(&outs);
        } else if (code == ER_OK)
            code = er_outputs_commit(&outs, &err);
        else {
            er_outputs_explain(&outs, err.msg, sizeof err.msg);
            er_outputs_abort(&outs);
        }
    }
    free(pos);
    if (code == ER_OK)
        return 0;
    fprintf(stderr, "%s: %s\n", cli->prog, err.msg);
    if (code == ER_ERR_USAGE) {
        er_cli_usage(cli, stderr);
        return 2;
    }
    return 1;
}

void er_cli_options(const er_cli *cli, FILE *f)
{
    static const char *types[] = {"flag", "int", "double", "string", "choice", "int2"};
    int k;
    fprintf(f, "# %s: name type values default file (tab-separated; '-' none)\n", cli->prog);
    fprintf(f, "positional\t%s\t%d\t%d\t%s\n", cli->synopsis, cli->npos_min, cli->npos_max,
            cli->roles ? cli->roles : "-");
    if (cli->keys)
        fprintf(f, "# keys: %s\n", cli->keys);
    for (k = 0; k < cli->nopts; k++) {
        const er_opt *o = &cli->opts[k];
        fprintf(f, "%s\t%s\t%s\t%s\t%c\n", o->name, types[o->type],
                o->type == ER_OPT_CHOICE ? o->choices : o->type == ER_OPT_FLAG ? "-" :
                o->metavar ? o->metavar : "-", o->def ? o->def : "-", o->file ? o->file : '-');
    }
}
