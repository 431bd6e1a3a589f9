/*
 * basins-internal.h - what basins.c and basins-file.c share (not part of
 * the API; see basins.h for the contracts).
 */
#ifndef SD_BASINS_INTERNAL_H
#define SD_BASINS_INTERNAL_H

#include "basins.h"

/* The cell at column i of row j, writable. */
sweep_point *bs_cell_rw(basins *b, int i, int j);
/* The point keys: plain ones, or for the second pass's cells (early exit
 * on and references held) the plain key, a tag and the references' hash. */
void bs_set_keys(basins *b);
/* 1 when every first-pass cell is present. */
int bs_all_coarse(const basins *b);
/* The references from the first-pass cells (all present), their hash and
 * b->early over them.  SD_ENOMEM. */
int bs_make_refs(basins *b, sd_err *err);

#endif /* SD_BASINS_INTERNAL_H */
