/*
 * format.h - text output helpers shared by commands: parameter rows, the
 * group list, and numbers in the one batch format.
 */
#ifndef SD_FORMAT_H
#define SD_FORMAT_H

#include <stdio.h>
#include "core/params.h"

/* Parameter groups in display order, NULL-terminated. */
extern const char *const fmt_groups[];
/* 1 when name is a group. */
int fmt_is_group(const char *name);
/* Resolve w, an argument of `show` or `reset`, among that command's words
 * (NULL-terminated: changed, derived, the groups, ...) and the parameter
 * names together: an exact word or name; else the one word or name it is
 * a prefix of, a name equal to it but for case counting too ("d" could
 * be D).  Returns 1 with *word set, 2 with *pd set, or 0 with the reason
 * in msg (ambiguous: every candidate; unknown: the nearest name). */
int fmt_resolve(const char *w, const char *const *words, const char **word,
                const param_desc **pd, char *msg, size_t n);
/* One parameter row: name, value, unit, default, meaning. */
void fmt_param_row(FILE *out, const sd_params *p, const param_desc *d);
void fmt_param_header(FILE *out);

#endif /* SD_FORMAT_H */
