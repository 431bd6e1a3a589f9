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
/* One parameter row: name, value, unit, default, meaning. */
void fmt_param_row(FILE *out, const sd_params *p, const param_desc *d);
void fmt_param_header(FILE *out);

#endif /* SD_FORMAT_H */
