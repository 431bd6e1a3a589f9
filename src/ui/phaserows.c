/* phaserows.c - rows of the mesh-cycle tables (see phaserows.h). */
#include <config.h>
#include "phaserows.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "core/mesh.h"

static int
cmp_row(const void *a, const void *b)
{
    const struct phaserow *x = a, *y = b;
    if (x->phi != y->phi)
        return x->phi < y->phi ? -1 : 1;
    return x->zone - y->zone;  /* left limit (double) before right (single) */
}

size_t
phaserows_make(const geom_pair *g, int side, int n, struct phaserow *rows)
{
    double phis = g->eps_m - 1.0, pitch = mesh_pitch_phase(g, side);
    int drive = side == MESH_DRIVE;
    size_t k = 0;
    const double eps = 1e-12;

    /* The switch instants and the pitch point, with one-sided limits. */
    struct phaserow ev[5] = {
        {0.0, PC_DOUBLE, ""}, {phis, PC_DOUBLE, ""}, {phis, PC_SINGLE, ""},
        {pitch, PC_SINGLE, ""}, {1.0, PC_SINGLE, ""}
    };
    snprintf(ev[0].tag, sizeof ev[0].tag, "double  <%s> switch", drive ? "Mi" : "k-in");
    snprintf(ev[1].tag, sizeof ev[1].tag, "double  <%s-> switch", drive ? "A" : "k-ds");
    snprintf(ev[2].tag, sizeof ev[2].tag, "single  <%s+> switch", drive ? "A" : "k-ds");
    snprintf(ev[3].tag, sizeof ev[3].tag, "single  pitch point");
    snprintf(ev[4].tag, sizeof ev[4].tag, "single  <%s-> switch", drive ? "C" : "k-sd");
    int with_pitch = pitch > phis && pitch < 1.0;
    for (int i = 0; i < 5; i++)
        if (i != 3 || with_pitch)
            rows[k++] = ev[i];
    for (int i = 1; i < n && k < PHASEROWS_MAX; i++) {
        double phi = (double)i / n;
        if (fabs(phi - phis) < eps || (with_pitch && fabs(phi - pitch) < eps))
            continue;
        rows[k].phi = phi;
        rows[k].zone = phi < phis ? PC_DOUBLE : PC_SINGLE;
        snprintf(rows[k].tag, sizeof rows[k].tag, "%s",
                 rows[k].zone == PC_DOUBLE ? "double" : "single");
        k++;
    }
    qsort(rows, k, sizeof *rows, cmp_row);
    return k;
}

void
phaserows_args(const struct cmd_args *a, int *nrows, int *side)
{
    *nrows = (int)cmd_opt_long(a, "--rows", 20);
    const char *w = cmd_opt(a, "--side");
    *side = w != NULL && strcmp(w, "back") == 0 ? MESH_BACK : MESH_DRIVE;
}
