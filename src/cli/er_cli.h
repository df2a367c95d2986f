/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_cli.h - command-line options declared once.
 *
 * A program declares its options in a table (name, type, default, range,
 * one line of help); the parser, the range checks and the usage text all come
 * from that table, so that they cannot disagree.  Options are "--name value"
 * or "--name=value" and may appear anywhere; "--" ends them.
 */
#ifndef ER_CLI_H
#define ER_CLI_H

#include <stdio.h>

#include "er_error.h"

typedef enum {
    ER_OPT_FLAG,   /* int*, set to 1 when present */
    ER_OPT_INT,    /* int* */
    ER_OPT_DOUBLE, /* double* */
    ER_OPT_STRING, /* const char** (points into argv) */
    ER_OPT_CHOICE, /* const char** among 'choices' ("a|b|c"); NULL when not
                      given and without a default */
    ER_OPT_INT2    /* int[2], two values: --size W H */
} er_opt_type;

typedef struct {
    const char *name;    /* without the leading "--" */
    er_opt_type type;
    void *value;         /* where the value goes (see er_opt_type) */
    const char *def;     /* default, as text; NULL: none (STRING stays NULL) */
    double min, max;     /* inclusive range of INT, DOUBLE, INT2 */
    const char *choices; /* for CHOICE */
    const char *metavar; /* name of the value in the usage */
    const char *help;    /* one line */
    char file;           /* STRING naming a file: 'i' input, 'o' output (see roles) */
} er_opt;

/* Options that several executables share, declared once. */
#define ER_OPT_COMPRESSION(level)                                                   \
    {"compression", ER_OPT_INT, (level), "1", 0, 9, NULL, "L",                      \
     "PNG (zlib) compression level", 0}
#define ER_OPT_LENS(file)                                                           \
    {"lens", ER_OPT_STRING, (file), NULL, 0, 0, NULL, "FILE",                       \
     "the lenses of both images (orsa_fundamental --lens: 'division lambda cx cy r0', "   \
     "one line per image): F and H relate undistorted pixels", 'i'}
#define ER_OPT_INLIERS(file)                                                        \
    {"inliers", ER_OPT_STRING, (file), NULL, 0, 0, NULL, "FILE",                    \
     "inliers: green crosses; with --matches the others are red", 'i'}

typedef struct {
    const char *prog;      /* program name */
    const char *synopsis;  /* positional arguments, e.g. "im0.png im1.png out.txt" */
    const char *purpose;   /* one line */
    const char *files;     /* one line per positional file: name and format */
    const er_opt *opts;
    int nopts;
    int npos_min, npos_max;
    /* One letter per positional argument: 'i' an input file, 'o' an output
     * file, '-' anything else; NULL: none are files.  Forms of different
     * lengths are separated by '|' ("iiiio|iiiiio": the one of as many
     * letters as arguments, else the first, read as far as it goes).  er_cli_run checks the
     * outputs against the inputs and each other and writes them all together
     * or not at all (er_outputs.h); the body sees temporary names. */
    const char *roles;
    /* The keys of the key=value lines the program prints on stdout, blank-
     * separated (some only with an option): declared with the options, so
     * that --help lists them ("stdout keys:") and --help-options too
     * ("# keys: ..."), and a test checks every printed key against them. */
    const char *keys;
} er_cli;

/* Key sets printed by shared code (er_rect_cli_print and its parts). */
#define ER_KEYS_DISPARITY                                                                \
    "disparity_min disparity_max disparity_raw_min disparity_raw_max "                  \
    "disparity_inside_fraction "
#define ER_KEYS_RECT_ERRORS "rect_error_mean_px rect_error_rms_px rect_error_max_px "
#define ER_KEYS_FRAME                                                                    \
    "output_size frame_shift_px frame_scale inliers_outside valid_fraction "

/* Parse argv.  Positional arguments are moved to the front of pos (size
 * argc), their number in *npos.  Returns ER_OK, 1 when --help was given, or
 * 2 when --help-options was given, or ER_ERR with a message (unknown
 * option, bad value, out of range, wrong number of positional arguments). */
int er_cli_parse(const er_cli *cli, int argc, char **argv, char **pos, int *npos,
                 er_error *err);

/* The declaration in a machine-readable form (--help-options): a line
 * "positional<TAB>synopsis<TAB>min<TAB>max<TAB>roles", then one line per
 * option "name<TAB>type<TAB>values<TAB>default<TAB>file role", '-' for none.
 * The Python wrapper builds its command lines from it. */
void er_cli_options(const er_cli *cli, FILE *f);

/* Print the usage text generated from the declaration. */
void er_cli_usage(const er_cli *cli, FILE *f);

/* The body of a program: the work on the positional arguments, with the
 * options in ctx.  Returns ER_OK, ER_ERR_USAGE (a usage error: the message
 * and the usage are printed, exit 2) or another code (exit 1). */
typedef int (*er_cli_body)(char **pos, int npos, void *ctx, er_error *err);

/* The whole of a program's main: parse argv by cli (--help prints the
 * usage, exit 0; a usage error prints "prog: message" and the usage, exit
 * 2), run body, print "prog: message" on stderr when it fails (exit 1).
 * Returns the exit status. */
int er_cli_run(const er_cli *cli, int argc, char **argv, er_cli_body body, void *ctx);

#endif
