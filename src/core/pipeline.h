/*
 * pipeline.h - the cached preprocessing stages of a session (ARCHITECTURE.md).
 *
 * Three stages, each a pure function of the inputs it reads, kept with the
 * hash of exactly those inputs (params_stage_key: the registry's stage tags
 * are the one declaration of what each builder reads, params.h):
 *   geometry   SD_ST_GEOM parameters
 *   stiffness  SD_ST_GEOM and SD_ST_MESH (with the inertias I1, I2: m_e)
 *   contact    SD_ST_GEOM, SD_ST_MESH and SD_ST_CONTACT (load sharing law,
 *              lubricant, friction switch, speed, power, inertias; the
 *              stiffness model when lsr is not linear)
 * The dimensionless dynamic parameters (omega, Fm, xi, eps, backside_phase,
 * preload, ...) feed none of them.  pipe_update recomputes only the stale
 * stages; on error every held result stays as it was.  The counters let the
 * UI (`show cache`) and the tests see what was computed and what reused.
 */
#ifndef SD_PIPELINE_H
#define SD_PIPELINE_H

#include <stdint.h>
#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "stiffness.h"
#include "friction.h"
#include "mesh.h"

enum { PIPE_GEOM, PIPE_STIFF, PIPE_CONTACT, PIPE_NSTAGES };
enum { PIPE_NONE, PIPE_COMPUTED, PIPE_REUSED };   /* last action of a stage */

typedef struct pipe_stage {
    const char *name;         /* "geometry", "stiffness", "contact" */
    int held;                 /* 1 when a result is held */
    uint64_t key;             /* input hash of the held result */
    unsigned long computed;   /* times computed */
    unsigned long reused;     /* times an update found it current */
    int last;                 /* PIPE_NONE, PIPE_COMPUTED or PIPE_REUSED */
} pipe_stage;

typedef struct sd_pipeline {
    geom_pair geom;           /* geometry stage result */
    stiff_model stiff;        /* stiffness stage: the evaluator behind the tables */
    mesh_tables mesh;         /* stiffness and contact stage tables */
    fric_op fric;             /* contact stage: friction operating point */
    int lsr;                  /* contact stage: load sharing law of the tables */
    pipe_stage stage[PIPE_NSTAGES];
} sd_pipeline;

/* Start empty (nothing held, counters 0). */
void pipe_init(sd_pipeline *pl);
/* Release everything held. */
void pipe_free(sd_pipeline *pl);

/* The input hash of stage i for parameters p. */
uint64_t pipe_key(const sd_params *p, int stage);

/* Bring stages 0 .. upto (PIPE_GEOM, PIPE_STIFF or PIPE_CONTACT) up to date
 * with p, recomputing only the stale ones; each stage found current counts
 * as reused.  On error nothing held changes (counters included). */
int pipe_update_to(sd_pipeline *pl, const sd_params *p, int upto, sd_err *err);
/* All stages. */
int pipe_update(sd_pipeline *pl, const sd_params *p, sd_err *err);

/* Stage i (NULL when out of range), and the word for its last action
 * ("-", "computed", "reused"). */
const pipe_stage *pipe_stage_get(const sd_pipeline *pl, int i);
const char *pipe_action_name(int last);

/* Every mesh quantity at phase phi of a side and zone, from the held
 * stages (stiffness needed; friction when the contact stage is held).
 * flags as for mesh_eval. */
int pipe_eval(const sd_pipeline *pl, int side, double phi, int zone, unsigned flags,
              mesh_point *out, sd_err *err);

#endif /* SD_PIPELINE_H */
