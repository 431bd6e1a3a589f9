/* test-pipeline.c - stage hashes, recomputation counts, failure atomicity. */
#include <config.h>
#include <math.h>
#include <string.h>
#include "core/pipeline.h"
#include "core/pcurve.h"
#include "tap.h"

static sd_pipeline pl;
static sd_err e;

/* Counters as a compact vector: computed counts of the three stages. */
static void
counts(unsigned long c[PIPE_NSTAGES])
{
    for (int i = 0; i < PIPE_NSTAGES; i++)
        c[i] = pipe_stage_get(&pl, i)->computed;
}

/* Update and report which stages were computed by this call (bit i). */
static int
update_bits(const sd_params *p)
{
    unsigned long a[PIPE_NSTAGES], b[PIPE_NSTAGES];
    counts(a);
    if (pipe_update(&pl, p, &e) != SD_OK)
        return -1;
    counts(b);
    int bits = 0;
    for (int i = 0; i < PIPE_NSTAGES; i++)
        if (b[i] != a[i])
            bits |= 1 << i;
    return bits;
}

#define B_G (1 << PIPE_GEOM)
#define B_S (1 << PIPE_STIFF)
#define B_C (1 << PIPE_CONTACT)

static void
test_counts(sd_params *p)
{
    ok(update_bits(p) == (B_G | B_S | B_C), "first update computes every stage");
    ok(pl.mesh.have_stiffness && pl.mesh.have_contact, "tables held");
    ok(update_bits(p) == 0, "second update computes nothing");
    const pipe_stage *s = pipe_stage_get(&pl, PIPE_STIFF);
    ok(s->held && s->computed == 1 && s->reused == 1 && s->last == PIPE_REUSED,
       "stiffness: held, computed 1, reused 1, last reused");
    ok(strcmp(s->name, "stiffness") == 0 && strcmp(pipe_action_name(s->last), "reused") == 0,
       "stage name and action word");

    /* The dimensionless dynamic parameters (SD_ST_TRAJ) feed no stage. */
    sd_params q = *p;
    q.omega = 1.3;
    q.Fm = 0.08;
    q.xi = 0.5;
    q.eps = 0.2;
    q.D = 1.7;
    q.steps = 1024;
    q.impacts = SD_IMPACTS_FULL;
    q.restitution = 0.6;
    q.damping_law = SD_DL_HUGUO;
    ok(update_bits(&q) == 0, "omega, Fm, xi, eps, D, impacts, e: nothing recomputed");
    ok(pipe_stage_get(&pl, PIPE_CONTACT)->reused == 2, "contact reused again");
    /* SD_ST_MODEL parameters that only the dimensionless model reads. */
    q.mesh_stiffness = SD_KW_SQUARE;
    q.kratio = 2.0;
    ok(update_bits(&q) == 0, "waveform and kratio: nothing recomputed");
    /* The studies' own parameters. */
    q.preload = SD_OFF;
    q.impact_k_mode = SD_IMPK_MI;
    ok(update_bits(&q) == 0, "preload, impact_k: nothing recomputed");

    q.speed = 3000.0;
    ok(update_bits(&q) == B_C, "speed: contact only");
    q.lsr = SD_LSR_COUPLED;
    ok(update_bits(&q) == B_C, "lsr: contact only");
    q.viscosity = 0.05;
    ok(update_bits(&q) == B_C, "viscosity: contact only");
    q.coupling = 0.4;
    ok(update_bits(&q) == (B_S | B_C), "coupling: stiffness and contact");
    q.I1 = 0.3e-6;
    ok(update_bits(&q) == (B_S | B_C), "inertia: stiffness (m_e) and contact");
    q.table_size = 800;
    ok(update_bits(&q) == (B_S | B_C), "table_size: stiffness and contact");
    ok(pl.mesh.drive.k.n1 + pl.mesh.drive.k.n2 >= 800
       && pl.mesh.drive.h.n1 == pl.mesh.drive.k.n1, "tables resized together");
    q.backside_phase = SD_BSPHASE_ZERO;
    /* backside_phase is the model's (model_build applies it): no table
     * and not even the geometry is recomputed. */
    ok(update_bits(&q) == 0 && pl.geom.dphi_k > 0.4, "backside_phase: nothing recomputed");
    q.z1 = 23;
    ok(update_bits(&q) == (B_G | B_S | B_C), "z1: everything");
    ok(pl.geom.z[0] == 23 && pl.stiff.g.z[0] == 23, "new geometry held by all stages");
    *p = q;
}

static void
test_keys(const sd_params *p)
{
    sd_params q = *p;
    ok(pipe_key(p, PIPE_GEOM) != pipe_key(p, PIPE_STIFF)
       && pipe_key(p, PIPE_STIFF) != pipe_key(p, PIPE_CONTACT), "stage keys differ");
    q.omega += 0.1;
    ok(pipe_key(&q, PIPE_CONTACT) == pipe_key(p, PIPE_CONTACT), "omega not in the keys");
    q = *p;
    q.face1 = 0.04;
    ok(pipe_key(&q, PIPE_GEOM) == pipe_key(p, PIPE_GEOM)
       && pipe_key(&q, PIPE_STIFF) != pipe_key(p, PIPE_STIFF), "face width: stiffness key");
    ok(pipe_stage_get(&pl, PIPE_NSTAGES) == NULL, "no stage past the last");
}

static void
test_atomic(sd_params *p)
{
    unsigned long a[PIPE_NSTAGES], b[PIPE_NSTAGES];
    double kav = pl.mesh.k_av, h0 = pl.mesh.drive.h.v[0];
    uint64_t key = pipe_stage_get(&pl, PIPE_STIFF)->key;
    counts(a);

    /* A refused geometry changes nothing. */
    sd_params q = *p;
    q.z1 = 12;
    ok(pipe_update(&pl, &q, &e) == SD_EGEOM, "z1 = 12 refused: %s", e.msg);
    counts(b);
    ok(memcmp(a, b, sizeof a) == 0 && pl.geom.z[0] == p->z1, "geometry and counters intact");

    /* A failure in the last stage keeps the new stiffness out as well. */
    q = *p;
    q.coupling = 0.9;
    q.power = 0.0;
    ok(pipe_update(&pl, &q, &e) == SD_EINVAL && strstr(e.msg, "power"),
       "power 0 refused in the contact stage: %s", e.msg);
    counts(b);
    ok(memcmp(a, b, sizeof a) == 0 && pl.mesh.k_av == kav && pl.mesh.drive.h.v[0] == h0
       && pipe_stage_get(&pl, PIPE_STIFF)->key == key, "stiffness and contact intact");
    /* A contact-only failure keeps the held contact tables. */
    q = *p;
    q.speed = 0.0;
    ok(pipe_update(&pl, &q, &e) == SD_EINVAL && pl.mesh.drive.h.v[0] == h0
       && pl.mesh.have_contact, "speed 0 refused, contact tables intact: %s", e.msg);
    ok(update_bits(p) == 0, "back to the held parameters: all reused");
}

static void
test_partial(sd_params *p)
{
    sd_params q = *p;
    q.hub_ratio = 0.45;
    ok(pipe_update_to(&pl, &q, PIPE_STIFF, &e) == SD_OK && pl.mesh.have_stiffness,
       "update up to the stiffness stage");
    ok(!pipe_stage_get(&pl, PIPE_CONTACT)->held, "old contact results dropped with the tables");
    mesh_point mp;
    ok(pipe_eval(&pl, MESH_DRIVE, 0.1, PC_DOUBLE, 0, &mp, &e) == SD_OK && mp.fr[0].mu == 0.0,
       "evaluation without the contact stage: no friction");
    ok(pipe_update(&pl, &q, &e) == SD_OK && pipe_stage_get(&pl, PIPE_CONTACT)->held
       && pipe_stage_get(&pl, PIPE_STIFF)->last == PIPE_REUSED, "contact stage completed");
    ok(pipe_update_to(&pl, &q, 7, &e) == SD_EINVAL, "unknown stage: %s", e.msg);
    *p = q;
}

static void
test_eval(void)
{
    mesh_point mp;
    double phis = pl.geom.eps_m - 1.0;
    size_t n1 = pl.mesh.drive.k.n1;
    double phi = pcurve_node_phi(&pl.mesh.drive.k, 7);
    ok(pipe_eval(&pl, MESH_DRIVE, phi, PC_DOUBLE, MESH_EVAL_COMPONENTS, &mp, &e) == SD_OK,
       "evaluate a point with components");
    is_rel(mp.k.k_cpl, pl.mesh.drive.k.v[7], 1e-15, "point stiffness = table node");
    is_rel(mp.h, pl.mesh.drive.h.v[7], 1e-15, "point h = table node");
    is_rel(mp.fr[1].mu, pl.mesh.drive.mu2.v[7], 1e-15, "point mu2 = table node");
    ok(mp.npairs == 2 && mp.comp[1].k_pair == mp.k.kp[1], "components per pair");
    is_abs(mp.L[0] + mp.L[1], 1.0, 1e-15, "shares add to 1");
    ok(mp.L_lin[0] > 0.0 && mp.L_stiff[0] > 0.0 && mp.L_cpl[0] > 0.0, "all three laws given");
    ok(pipe_eval(&pl, MESH_BACK, 0.9, PC_SINGLE, 0, &mp, &e) == SD_OK && mp.npairs == 1
       && mp.L[0] == 1.0 && mp.f[1] == 0.0, "back single zone point");
    ok(pcurve_node_zone(&pl.mesh.drive.k, n1) == PC_SINGLE
       && pcurve_node_phi(&pl.mesh.drive.k, n1) == phis, "switch node at eps_m - 1");
    ok(pipe_eval(&pl, MESH_DRIVE, 1.2, PC_SINGLE, 0, &mp, &e) == SD_EINVAL,
       "phase 1.2 refused: %s", e.msg);
}

int
main(void)
{
    sd_params p;
    gsl_set_error_handler_off();
    params_default(&p);
    pipe_init(&pl);
    mesh_point mp;
    ok(pipe_eval(&pl, MESH_DRIVE, 0.1, PC_DOUBLE, 0, &mp, &e) == SD_EINVAL,
       "evaluation before any update refused: %s", e.msg);
    ok(pipe_stage_get(&pl, PIPE_GEOM)->last == PIPE_NONE
       && strcmp(pipe_action_name(PIPE_NONE), "-") == 0, "nothing held at start");
    test_counts(&p);
    test_keys(&p);
    test_atomic(&p);
    test_partial(&p);
    test_eval();
    pipe_free(&pl);
    ok(!pipe_stage_get(&pl, PIPE_STIFF)->held && pl.mesh.drive.k.v == NULL, "freed");
    return tap_done();
}
