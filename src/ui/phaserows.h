/*
 * phaserows.h - the rows of a table over one mesh cycle: a uniform grid of
 * phases plus the switch instants as rows of their own (left and right
 * limits), and the pitch point, each with its zone and a label.  Shared by
 * stiffness, loadshare and friction.
 */
#ifndef SD_PHASEROWS_H
#define SD_PHASEROWS_H

#include <stddef.h>
#include "core/geometry.h"

#define PHASEROWS_MAX 4200

struct phaserow {
    double phi;               /* phase of the side, [0, 1] */
    int zone;                 /* PC_DOUBLE or PC_SINGLE (the one integrated) */
    char tag[40];             /* "double", "single", with "<Mi>"-style switch marks */
};

/* Fill rows for a side (MESH_DRIVE or MESH_BACK) with n grid intervals;
 * returns the number of rows. */
size_t phaserows_make(const geom_pair *g, int side, int n, struct phaserow *rows);

/* The common options of the cycle tables, for their cmd_opt lists, and
 * their values (nrows 20 and the drive side unless given). */
#define PHASEROWS_OPTS \
    {"--side", OPT_WORD, "drive|back", "the flank tabulated (default drive)", 0, 0, 0}, \
    {"--rows", OPT_INT, "N", "grid intervals per mesh period (default 20)", 2, 4000, 0}
struct cmd_args;
void phaserows_args(const struct cmd_args *a, int *nrows, int *side);

#endif /* SD_PHASEROWS_H */
