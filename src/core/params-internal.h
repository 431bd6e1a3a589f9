/*
 * params-internal.h - what params.c (the registry) and params-text.c (values
 * as text) share; not part of the core's interface.
 */
#ifndef SD_PARAMS_INTERNAL_H
#define SD_PARAMS_INTERNAL_H

#include "params.h"

/* The default of d as a stored value. */
void pr_default_value(const param_desc *d, param_value *v);
/* Entries of a NULL-terminated word list (0 for NULL). */
int pr_nwords(const char *const *w);
/* A REALENUM holds a value when its mode is past the named words. */
int pr_realenum_is_value(const param_desc *d, int mode);

#endif /* SD_PARAMS_INTERNAL_H */
