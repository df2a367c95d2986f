/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_io.h - text file formats shared by all executables, and atomic output.
 *
 * Matches: one match per line, "x0 y0 x1 y1" (x0 in image 0, x1 in image 1,
 *   pixel coordinates, pixel centres at integer coordinates).
 * Matrices: a 3x3 matrix (F, H) as 3 lines of 3 numbers; a 3x4 camera matrix
 *   as 3 lines of 4.  Readers also accept the bracket form written by IPOL's
 *   tools, "[a b c; d e f; g h i]" (on one or several lines, commas allowed).
 * Everywhere: '#' starts a comment up to the end of the line; blank lines are
 *   ignored; anything else that does not parse is an error naming the file and
 *   the line, never silently skipped.  Non-finite numbers are errors.
 *
 * Output files are written atomically: to a temporary file in the same
 * folder, renamed over the target only when everything was written, so that
 * a failed run leaves no half-written file.
 */
#ifndef ER_IO_H
#define ER_IO_H

#include <stdio.h>

#include "er_error.h"
#include "er_lens.h"
#include "er_match.h"


/* Atomic output file.  er_atomic_open returns the stream to write to (NULL
 * and err set on failure); er_atomic_commit closes it and renames it to the
 * target (ER_OK), or removes it on any write error; er_atomic_abort removes
 * it.  Exactly one of commit / abort must follow a successful open. */
typedef struct {
    FILE *f;
    char *tmp;
    char *path;
} er_atomic;

FILE *er_atomic_open(er_atomic *a, const char *path, er_error *err);
int er_atomic_commit(er_atomic *a, er_error *err);
void er_atomic_abort(er_atomic *a);

/* Read a match file.  On success *m (owned by the caller, free()) holds *n
 * matches (possibly 0) and *lines (if not NULL, owned by the caller) the
 * 1-based line number of each. */
int er_matches_read(er_match **m, int **lines, int *n, const char *path,
                    er_error *err);
/* Write n matches, atomically. */
int er_matches_write(const char *path, const er_match *m, int n, er_error *err);

/* Read a rows x cols matrix (row-major into M) from a file. */
int er_matrix_read(double *M, int rows, int cols, const char *path,
                   er_error *err);
/* The same from a string (name is used in messages). */
int er_matrix_parse(double *M, int rows, int cols, const char *text,
                    const char *name, er_error *err);
/* Write a rows x cols matrix, atomically, %.17g (exact round trip). */
int er_matrix_write(const char *path, const double *M, int rows, int cols,
                    er_error *err);

/* The largest text input read (matches, matrices, lenses, points): a
 * million matches take 60 MB; more is refused before it fills the memory. */
#define ER_TEXT_MAX_BYTES (256L << 20)

/* path opened for reading when it is a regular file: opened without
 * blocking (a FIFO would wait for a writer forever), its type checked on the
 * opened descriptor, then made blocking.  NULL and err ("cannot open P: why",
 * "P: not a regular file") otherwise.  Every reader of the project (text,
 * PNG, the glue's decoder and calibration files) opens its input so. */
FILE *er_open_regular(const char *path, er_error *err);

/* Read a whole file into a new NUL-terminated string (caller frees): a
 * regular file (not a device or a pipe: /dev/zero never ends) of at most
 * ER_TEXT_MAX_BYTES. */
char *er_read_file(const char *path, size_t *len, er_error *err);

/* Points, one per line "x y" (the format of matches, two numbers): a new
 * array of 2 n doubles (free()), the line of each in *lines (may be NULL).
 * er_points_write writes them back with the precision of a double (a
 * non-finite one refused). */
int er_points_read(double **xy, int **lines, int *n, const char *path, er_error *err);
int er_points_write(const char *path, const double *xy, int n, er_error *err);

/* The lenses of images 0 and 1 (L[2]) in the file format of er_lens.h. */
int er_lens_write(const char *path, const er_lens *L, er_error *err);
int er_lens_read(er_lens *L, const char *path, er_error *err);

/* One lens as one line of that format (no newline), and back: "division
 * lambda cx cy r0" or "opencv fx fy cx cy n k1 ... kn" (the message of a
 * bad line says what is wrong, without a place: the caller adds it). */
void er_lens_print(FILE *f, const er_lens *L);
int er_lens_parse(er_lens *L, const char *line, er_error *err);

/* The next line of a text buffer, cut in place (its '\n' replaced by '\0');
 * *rest moves past it and *ln counts it.  NULL at the end of the text. */
char *er_text_next_line(char **rest, int *ln);

#endif
