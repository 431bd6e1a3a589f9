/*
 * fixtures.h - what the unit tests of sweeps, maps and MPI's shared runs
 * (test-sweep.c, test-map.c, test-dist.c) set up alike: the no-impact
 * model with a square-wave stiffness and coarse numerics, so that a sweep
 * takes milliseconds and a map a fraction of a second, and a map of omega
 * times Fm over it.
 */
#ifndef SD_TESTS_FIXTURES_H
#define SD_TESTS_FIXTURES_H

#include <stdio.h>
#include <string.h>
#include "core/params.h"
#include "core/map.h"

static inline void
fixture_params(sd_params *p)
{
    params_default(p);
    p->mesh_stiffness = SD_KW_SQUARE;
    p->impacts = SD_IMPACTS_OFF;
    p->Fm = 0.1;
    p->xi = 0.15;
    p->eps = 0.2;
    p->steps = 128;
}

/* omega 0.5..to1 in n1 (step 0.25 for the ranges used) times Fm
 * 0.05..to2 in n2, chunks of 4 along omega, 60 transient and 30 kept
 * periods a cell. */
static inline void
fixture_map(map_spec *s, double to1, int n1, double to2, int n2)
{
    memset(s, 0, sizeof *s);
    snprintf(s->row.param, sizeof s->row.param, "omega");
    s->row.from = 0.5;
    s->row.to = to1;
    s->row.n = n1;
    s->row.dirs = SWEEP_UP;
    s->row.start = SWEEP_START_CONTINUE;
    s->row.transient = 60;
    s->row.keep = 30;
    s->row.chunk = 4;
    snprintf(s->param2, sizeof s->param2, "Fm");
    s->from2 = 0.05;
    s->to2 = to2;
    s->n2 = n2;
}

#endif /* SD_TESTS_FIXTURES_H */
