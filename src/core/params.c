/* params.c - the parameter registry, units, defaults, lookup and hashes (see params.h);
 * values as text are in params-text.c. */
#include <config.h>
#include "params.h"
#include "params-internal.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define OFF(f) offsetof(sd_params, f)

/* ===================== Units ===================== */

typedef struct unit_def {
    int dim;
    const char *name;
    double factor;            /* SI per unit */
} unit_def;

/* The first unit listed for a dimension is the display unit only where a
 * parameter does not name its own. */
static const unit_def units[] = {
    {SD_DIM_LENGTH, "m", 1.0},
    {SD_DIM_LENGTH, "mm", 1e-3},
    {SD_DIM_LENGTH, "um", 1e-6},
    {SD_DIM_LENGTH, "\xc2\xb5m", 1e-6},
    {SD_DIM_LENGTH, "nm", 1e-9},
    {SD_DIM_LENGTH, "cm", 1e-2},
    {SD_DIM_ANGLE, "rad", 1.0},
    {SD_DIM_ANGLE, "deg", DEG},
    {SD_DIM_PRESSURE, "Pa", 1.0},
    {SD_DIM_PRESSURE, "kPa", 1e3},
    {SD_DIM_PRESSURE, "MPa", 1e6},
    {SD_DIM_PRESSURE, "GPa", 1e9},
    {SD_DIM_SPEED, "rpm", 1.0},
    {SD_DIM_SPEED, "r/min", 1.0},
    {SD_DIM_SPEED, "rad/s", 60.0 / (2.0 * M_PI)},
    {SD_DIM_SPEED, "Hz", 60.0},
    {SD_DIM_POWER, "W", 1.0},
    {SD_DIM_POWER, "kW", 1e3},
    {SD_DIM_POWER, "MW", 1e6},
    {SD_DIM_VISCOSITY, "Pas", 1.0},
    {SD_DIM_VISCOSITY, "Pa.s", 1.0},
    {SD_DIM_VISCOSITY, "mPas", 1e-3},
    {SD_DIM_VISCOSITY, "mPa.s", 1e-3},
    {SD_DIM_VISCOSITY, "cP", 1e-3},
    {SD_DIM_INERTIA, "kgm2", 1.0},
    {SD_DIM_INERTIA, "kg.m2", 1.0},
    {SD_DIM_INERTIA, "kgmm2", 1e-6},
    {SD_DIM_INERTIA, "kg.mm2", 1e-6},
    {SD_DIM_INERTIA, "gmm2", 1e-9},
    {SD_DIM_STIFFNESS, "N/m", 1.0},
    {SD_DIM_STIFFNESS, "N/um", 1e6},
    {SD_DIM_STIFFNESS, "MN/m", 1e6},
    {SD_DIM_STIFFNESS, "GN/m", 1e9},
    {SD_DIM_TORQUE, "Nm", 1.0},
    {SD_DIM_TORQUE, "N.m", 1.0},
    {SD_DIM_TORQUE, "N m", 1.0},      /* as `show` prints it */
    {SD_DIM_TORQUE, "kNm", 1e3},
    {SD_DIM_TORQUE, "kN m", 1e3},
    {SD_DIM_DENSITY, "kg/m3", 1.0},
    {SD_DIM_DAMPING, "Ns/m", 1.0},
    {SD_DIM_DAMPING, "N.s/m", 1.0},
    {SD_DIM_DAMPING, "N s/m", 1.0},   /* as `show` prints it */
    {SD_DIM_DAMPING, "kNs/m", 1e3},
    {SD_DIM_DENSITY, "g/cm3", 1e3},
};
#define N_UNITS (sizeof units / sizeof units[0])

int
params_unit_factor(int dim, const char *u, double *factor)
{
    for (size_t i = 0; i < N_UNITS; i++)
        if (units[i].dim == dim && strcmp(units[i].name, u) == 0) {
            *factor = units[i].factor;
            return 0;
        }
    return -1;
}

const char *
params_units(int dim)
{
    static const char *const lists[SD_DIM_COUNT] = {
        [SD_DIM_NONE] = "",
        [SD_DIM_LENGTH] = "m mm um nm cm",
        [SD_DIM_ANGLE] = "rad deg",
        [SD_DIM_PRESSURE] = "Pa kPa MPa GPa",
        [SD_DIM_SPEED] = "rpm r/min rad/s Hz",
        [SD_DIM_POWER] = "W kW MW",
        [SD_DIM_VISCOSITY] = "Pas Pa.s mPas cP",
        [SD_DIM_INERTIA] = "kgm2 kgmm2 gmm2",
        [SD_DIM_STIFFNESS] = "N/m N/um MN/m GN/m",
        [SD_DIM_TORQUE] = "Nm N.m kNm",
        [SD_DIM_DENSITY] = "kg/m3 g/cm3",
        [SD_DIM_DAMPING] = "Ns/m N.s/m kNs/m",
    };
    return (dim >= 0 && dim < SD_DIM_COUNT) ? lists[dim] : "";
}

/* ===================== The registry ===================== */

static const char *const w_onoff[] = {"off", "on", NULL};
static const char *const w_impacts[] = {"off", "boundary", "full", NULL};
static const char *const w_dlaw[] = {"paper", "hc", "ln", "flores", "huguo", NULL};
static const char *const w_lsr[] = {"linear", "stiffness", "coupled", NULL};
static const char *const w_backside[] = {"dynamic", "literal", NULL};
static const char *const w_bsphase[] = {"derived", "zero", NULL};
static const char *const w_rlaw[] = {"fixed", "viscous", NULL};
static const char *const w_caprule[] = {"dynamic", "load", NULL};
static const char *const w_kwave[] = {"table", "constant", "sine", "square", NULL};
static const char *const w_method[] = {"rk4", "rkf45", "rk8pd", NULL};
static const char *const w_istep[] = {"graded", "plain", NULL};
static const char *const w_charset[] = {"auto", "braille", "ascii", NULL};
static const char *const w_figstyle[] = {"paper", "screen", NULL};
static const char *const w_tip[] = {"derived", NULL};
static const char *const w_backlash[] = {"unset", NULL};
static const char *const w_impk[] = {"event", "mi", NULL};
static const char *const w_mapping[] = {"dimensionless", "operating", NULL};
static const char *const w_torque[] = {"derived", NULL};
static const char *const w_ste[] = {"unset", NULL};
static const char *const w_cmesh[] = {"ratio", NULL};
static const char *const w_units[] = {"dimensionless", "engineering", NULL};
static const char *const w_inertia[] = {"given", "solid", NULL};

#define G SD_ST_GEOM
#define M SD_ST_MESH
#define C SD_ST_CONTACT
#define MO SD_ST_MODEL
#define T SD_ST_TRAJ
#define A SD_ST_ANALYSIS
#define S SD_ST_STUDY
#define DI SD_ST_DISPLAY
/* Copied by model_build, and reaching both the trajectory and its analysis. */
#define DY (SD_ST_MODEL | SD_ST_TRAJ | SD_ST_ANALYSIS)

/* The last argument of X_*: 1 for the parameters added after the file
 * formats (late), through L_*. */
#define X_REAL(n, g, f, dim, u, lo, hi, d, st, h, late) \
    {n, g, SD_PT_REAL, OFF(f), 0, dim, u, lo, hi, NULL, d, 0, st, h, late}
#define X_ENUM(n, g, f, w, d, st, h, late) \
    {n, g, SD_PT_ENUM, OFF(f), 0, SD_DIM_NONE, "", 0, 0, w, d, 0, st, h, late}
#define X_RENUM(n, g, f, fm, w, dim, u, lo, hi, d, dm, st, h, late) \
    {n, g, SD_PT_REALENUM, OFF(f), OFF(fm), dim, u, lo, hi, w, d, dm, st, h, late}
#define P_INT(n, g, f, u, lo, hi, d, st, h) \
    {n, g, SD_PT_INT, OFF(f), 0, SD_DIM_NONE, u, lo, hi, NULL, d, 0, st, h, 0}
#define P_REAL(...) X_REAL(__VA_ARGS__, 0)
#define P_ENUM(...) X_ENUM(__VA_ARGS__, 0)
#define P_RENUM(...) X_RENUM(__VA_ARGS__, 0)
#define L_REAL(...) X_REAL(__VA_ARGS__, 1)
#define L_ENUM(...) X_ENUM(__VA_ARGS__, 1)
#define L_RENUM(...) X_RENUM(__VA_ARGS__, 1)

const param_desc params_table[] = {
    /* gear */
    P_INT("z1", "gear", z1, "teeth", 12, 400, 21, G, "pinion (driver) tooth number"),
    P_INT("z2", "gear", z2, "teeth", 12, 400, 26, G, "gear tooth number"),
    P_REAL("module", "gear", module, SD_DIM_LENGTH, "mm", 0.1e-3, 100e-3, 5e-3, G,
           "module m"),
    P_REAL("alpha", "gear", alpha, SD_DIM_ANGLE, "deg", 10 * DEG, 35 * DEG, 20 * DEG, G,
           "pressure angle alpha0"),
    P_REAL("face1", "gear", face1, SD_DIM_LENGTH, "mm", 0.1e-3, 2.0, 50e-3, M | C,
           "pinion face width B1"),
    P_REAL("face2", "gear", face2, SD_DIM_LENGTH, "mm", 0.1e-3, 2.0, 45e-3, M | C,
           "gear face width B2"),
    P_REAL("E1", "gear", E1, SD_DIM_PRESSURE, "GPa", 1e9, 1500e9, 163e9, M | C,
           "pinion Young's modulus"),
    P_REAL("E2", "gear", E2, SD_DIM_PRESSURE, "GPa", 1e9, 1500e9, 211e9, M | C,
           "gear Young's modulus"),
    P_REAL("nu1", "gear", nu1, SD_DIM_NONE, "", 0.0, 0.49, 0.277, M | C,
           "pinion Poisson's ratio"),
    P_REAL("nu2", "gear", nu2, SD_DIM_NONE, "", 0.0, 0.49, 0.33, M | C,
           "gear Poisson's ratio"),
    P_REAL("I1", "gear", I1, SD_DIM_INERTIA, "kgmm2", 1e-12, 1e4, 0.21e-6, M | C | S,
           "pinion polar moment of inertia"),
    P_REAL("I2", "gear", I2, SD_DIM_INERTIA, "kgmm2", 1e-12, 1e4, 0.26e-6, M | C | S,
           "gear polar moment of inertia"),
    P_REAL("addendum_coef", "gear", addendum_coef, SD_DIM_NONE, "module", 0.5, 1.5, 1.0, G,
           "addendum coefficient ha* (addendum ha* m)"),
    P_REAL("clearance_coef", "gear", clearance_coef, SD_DIM_NONE, "module", 0.05, 0.6, 0.25, G,
           "clearance coefficient c* (dedendum (ha*+c*) m)"),
    P_RENUM("tip_radius", "gear", tip_radius, tip_mode, w_tip, SD_DIM_NONE, "module", 0.0, 0.6,
            0.0, SD_TIP_DERIVED, G,
            "rack tip radius rho* (derived: c*/(1-sin alpha0))"),
    P_REAL("hub_ratio", "gear", hub_ratio, SD_DIM_NONE, "", 0.05, 0.95, 0.5, M | C,
           "hub bore radius over root radius r_int/r_f (Sainsot term)"),
    P_REAL("coupling", "gear", coupling, SD_DIM_NONE, "", 0.0, 1.0, 1.0, M,
           "adjacent-tooth foundation coupling kappa"),
    P_RENUM("backlash", "gear", backlash, backlash_mode, w_backlash, SD_DIM_LENGTH, "um",
            0.0, 10e-3, 0.0, SD_BACKLASH_UNSET, DI,
            "total backlash along the LOA (dimensional meaning only)"),
    /* operating point */
    P_REAL("speed", "operating", speed, SD_DIM_SPEED, "rpm", 1.0, 1e6, 1000.0, C | S,
           "pinion speed n_p"),
    P_REAL("power", "operating", power, SD_DIM_POWER, "W", 1e-3, 1e9, 800.0, C | S,
           "transmitted power"),
    /* lubricant */
    P_REAL("viscosity", "lubricant", viscosity, SD_DIM_VISCOSITY, "cP", 0.1e-3, 10.0, 30e-3,
           C, "inlet dynamic viscosity nu0"),
    P_REAL("roughness", "lubricant", roughness, SD_DIM_LENGTH, "um", 0.01e-6, 10e-6, 0.4e-6,
           C, "composite RMS surface roughness S"),
    P_ENUM("friction", "lubricant", friction, w_onoff, SD_ON, C,
           "time-varying friction (Xu et al.) in the equation of motion"),
    /* model */
    P_REAL("Fm", "model", Fm, SD_DIM_NONE, "", 0.0, 100.0, 0.5, DY, "mean load coefficient"),
    P_REAL("omega", "model", omega, SD_DIM_NONE, "", 1e-3, 100.0, 1.2, DY,
           "mesh frequency over natural frequency"),
    P_REAL("xi", "model", xi, SD_DIM_NONE, "", 0.0, 10.0, 0.05, DY, "mesh damping ratio"),
    P_REAL("eps", "model", eps, SD_DIM_NONE, "", 0.0, 100.0, 0.12, DY,
           "transmission error amplitude"),
    P_REAL("D", "model", D, SD_DIM_NONE, "", 0.0, 100.0, 1.0, DY, "dimensionless half backlash"),
    P_REAL("phase0", "model", phase0, SD_DIM_NONE, "", 0.0, 0.999999, 0.0, DY,
           "mesh phase at tau = 0"),
    P_ENUM("impacts", "model", impacts, w_impacts, SD_IMPACTS_BOUNDARY, DY,
           "tooth impacts: off, boundary (with S0 diagnostics), full (S1 pulses; not coherent, MODEL.md 6.6)"),
    P_REAL("restitution", "model", restitution, SD_DIM_NONE, "", 0.01, 1.0, 1.0, DY | S,
           "coefficient of restitution e"),
    P_ENUM("damping_law", "model", damping_law, w_dlaw, SD_DL_PAPER, DY | S,
           "hysteresis damping law of the impact contact"),
    P_REAL("contact_index", "model", contact_index, SD_DIM_NONE, "", 1.0, 2.0, 10.0 / 9.0,
           DY | S, "exponent n of the contact law"),
    P_REAL("impact_damping", "model", impact_damping, SD_DIM_NONE, "", 0.0, 1.0, 1.0, DY,
           "c_v, viscous mesh damping kept during impacts"),
    P_REAL("pulse_scale", "model", pulse_scale, SD_DIM_NONE, "", 0.0, 10.0, 1.0, DY,
           "a_S1, switching-impact pulse scale (impacts full)"),
    P_ENUM("lsr", "model", lsr, w_lsr, SD_LSR_LINEAR, C | S, "load sharing law"),
    P_INT("xi_factor", "model", xi_factor, "", 1, 2, 1, DY,
          "damping convention c_xi: 1 (as printed) or 2 (textbook 2 xi)"),
    P_ENUM("backside", "model", backside, w_backside, SD_BACKSIDE_LITERAL, DY,
           "back-side rule: dynamic, or the paper's literal F_ik < F_k rule"),
    P_ENUM("backside_phase", "model", backside_phase, w_bsphase, SD_BSPHASE_DERIVED, DY,
           "back-side phase offset: derived from geometry, or zero"),
    P_ENUM("mesh_stiffness", "model", mesh_stiffness, w_kwave, SD_KW_TABLE, DY,
           "stiffness waveform: geometric table or a validation waveform"),
    P_REAL("kratio", "model", kratio, SD_DIM_NONE, "", 1.0, 10.0, 1.5, DY,
           "square wave: double over single zone stiffness"),
    P_REAL("kamp", "model", kamp, SD_DIM_NONE, "", 0.0, 0.9, 0.2, DY,
           "sine wave: relative amplitude"),
    P_ENUM("restitution_law", "model", restitution_law, w_rlaw, SD_RL_FIXED, DY,
           "impact restitution: fixed (restitution), or viscous (from xi and k)"),
    P_ENUM("capture_rule", "model", capture_rule, w_caprule, SD_CAP_DYNAMIC, DY,
           "capture: dynamic (rule 3), or load (none while the impact peak exceeds the load)"),
    /* impact studies */
    P_RENUM("impact_k", "study", impact_k, impact_k_mode, w_impk, SD_DIM_STIFFNESS, "N/m",
            1e3, 1e14, 0.0, SD_IMPK_EVENT, S,
            "stiffness of the impact studies: event, mi or a value"),
    P_ENUM("preload", "study", preload, w_onoff, SD_ON, MO | T | S,
           "switching-impact preload in the meshing-cycle study"),
    /* numerics */
    P_INT("steps", "numerics", steps, "", 16, 1 << 20, 512, DY,
          "RK4 steps per forcing period"),
    P_INT("transient", "numerics", transient, "periods", 0, 10000000, 500, MO | A,
          "forcing periods discarded before analysis"),
    P_INT("keep", "numerics", keep, "periods", 1, 1000000, 200, MO | A,
          "forcing periods kept for analysis"),
    P_REAL("tol", "numerics", tol, SD_DIM_NONE, "", 1e-14, 1.0, 1e-6, DY,
           "rkf45/rk8pd error tolerance per step (absolute and relative)"),
    P_REAL("period_tol", "numerics", period_tol, SD_DIM_NONE, "", 1e-15, 1.0, 1e-6, MO | A,
           "period detection tolerance on the Poincare points (units of D)"),
    P_REAL("lyap_tol", "numerics", lyap_tol, SD_DIM_NONE, "", 0.0, 10.0, 0.01, MO | A,
           "exponent threshold between quasi-periodic and chaos, per unit tau"),
    P_ENUM("method", "numerics", method, w_method, SD_METHOD_RK4, DY,
           "integrator (all end steps at events)"),
    P_ENUM("impact_steps", "numerics", impact_steps, w_istep, SD_ISTEP_GRADED, DY,
           "rk4 at impact-episode ends: graded sub-steps (fourth order) or plain (faster)"),
    P_REAL("x0", "numerics", x0, SD_DIM_NONE, "", -1e6, 1e6, 0.0, DY, "initial displacement"),
    P_REAL("v0", "numerics", v0, SD_DIM_NONE, "", -1e6, 1e6, 0.0, DY, "initial velocity"),
    P_INT("table_size", "numerics", table_size, "", 400, 20000, 500, M | C,
          "mesh-phase table nodes per mesh period"),
    /* display */
    P_ENUM("charset", "display", charset, w_charset, SD_CHARSET_AUTO, DI,
           "text plot cells: auto (braille when UTF-8), braille, ascii"),
    P_INT("plot_height", "display", plot_height, "rows", 0, 200, 0, DI,
          "text plot rows inside the frame (0: from the width)"),
    /* Last, so that adding it moved no other line of the files that list
     * every parameter; tagged DI as it changes no result, only what runs. */
    P_INT("mem_limit", "numerics", mem_limit, "MiB", 16, 1 << 20, 2048, DI,
          "memory a run or a sweep, map or basins grid may hold, estimated before it starts (larger: refused)"),
    /* After mem_limit, for the same reason; display only, so no key moves. */
    P_ENUM("figure_style", "display", figure_style, w_figstyle, SD_FIGSTYLE_PAPER, DI,
           "gnuplot figures: paper (text and lines for one 85 mm journal column) or screen"),
    /* Added after the file formats (late: at their defaults they change no
     * key and no file).  The operating point and real masses (MODEL.md 6.7):
     * under mapping operating, omega follows speed, Fm the torque and
     * backlash, eps the static TE (when given) and backlash. */
    L_ENUM("mapping", "operating", mapping, w_mapping, SD_MAP_DIMENSIONLESS, S,
           "omega, Fm, eps as set (dimensionless), or from speed, torque, static_te, backlash"),
    L_RENUM("torque", "operating", torque, torque_mode, w_torque, SD_DIM_TORQUE, "Nm", 1e-6,
            1e9, 0.0, SD_TORQUE_DERIVED, C | S,
            "pinion torque T_p (derived: power/speed)"),
    L_RENUM("static_te", "operating", ste, ste_mode, w_ste, SD_DIM_LENGTH, "um", 0.0, 10e-3, 0.0,
            SD_STE_UNSET, S, "static transmission error amplitude e_a (mapping operating)"),
    L_ENUM("inertia", "gear", inertia, w_inertia, SD_INERTIA_GIVEN, M | C | S,
           "polar inertias: I1 and I2 as given, or of solid steel blanks from the geometry"),
    L_REAL("blank_density", "gear", density, SD_DIM_DENSITY, "kg/m3", 1e3, 3e4, 7850.0, M | C | S,
           "density of the blanks for inertia solid"),
    L_RENUM("mesh_damping", "operating", cmesh, cmesh_mode, w_cmesh, SD_DIM_DAMPING, "Ns/m", 0.0,
            1e9, 0.0, SD_CMESH_RATIO, S,
            "mesh damping C (mapping operating: xi = C/(c_xi m_e w_n)); ratio: xi as set"),
    L_ENUM("units", "display", units, w_units, SD_UNITS_DIMENSIONLESS, DI,
           "results also in engineering units (um, m/s, N, s; needs a backlash), or not"),
};
const size_t params_count = sizeof params_table / sizeof params_table[0];

#undef G
#undef M
#undef C
#undef MO
#undef T
#undef A
#undef S
#undef DI
#undef DY

/* ===================== Access ===================== */

static int *
iptr(sd_params *p, size_t off)
{
    return (int *)((char *)p + off);
}

static double *
dptr(sd_params *p, size_t off)
{
    return (double *)((char *)p + off);
}

static const int *
ciptr(const sd_params *p, size_t off)
{
    return (const int *)((const char *)p + off);
}

static const double *
cdptr(const sd_params *p, size_t off)
{
    return (const double *)((const char *)p + off);
}

void
pr_default_value(const param_desc *d, param_value *v)
{
    v->x = 0.0;
    v->mode = 0;
    switch (d->type) {
    case SD_PT_INT:
    case SD_PT_REAL:
        v->x = d->def;
        break;
    case SD_PT_ENUM:
        v->mode = (int)d->def;
        break;
    case SD_PT_REALENUM:
        v->x = d->def;
        v->mode = d->def_mode;
        break;
    }
}


int
params_store(sd_params *p, const param_desc *d, const param_value *v)
{
    int nw = pr_nwords(d->words);
    switch (d->type) {
    case SD_PT_INT:
        /* The conversion is undefined outside int (and for NaN). */
        if (!(v->x > (double)INT_MIN - 1.0 && v->x < (double)INT_MAX + 1.0))
            return SD_EINVAL;
        *iptr(p, d->off) = (int)v->x;
        break;
    case SD_PT_REAL:
        *dptr(p, d->off) = v->x;
        break;
    case SD_PT_ENUM:
        if (v->mode < 0 || v->mode >= nw)
            return SD_EINVAL;
        *iptr(p, d->off) = v->mode;
        break;
    case SD_PT_REALENUM:
        if (v->mode < 0 || v->mode > nw)
            return SD_EINVAL;
        *dptr(p, d->off) = v->x;
        *iptr(p, d->off_mode) = v->mode;
        break;
    }
    return SD_OK;
}

void
params_load(const sd_params *p, const param_desc *d, param_value *v)
{
    v->x = 0.0;
    v->mode = 0;
    switch (d->type) {
    case SD_PT_INT:
        v->x = *ciptr(p, d->off);
        break;
    case SD_PT_REAL:
        v->x = *cdptr(p, d->off);
        break;
    case SD_PT_ENUM:
        v->mode = *ciptr(p, d->off);
        break;
    case SD_PT_REALENUM:
        v->x = *cdptr(p, d->off);
        v->mode = *ciptr(p, d->off_mode);
        break;
    }
}

void
params_reset_one(sd_params *p, const param_desc *d)
{
    param_value v;
    pr_default_value(d, &v);
    params_store(p, d, &v);
}

void
params_default(sd_params *p)
{
    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < params_count; i++)
        params_reset_one(p, &params_table[i]);
}

int
pr_nwords(const char *const *w)
{
    int n = 0;
    while (w != NULL && w[n] != NULL)
        n++;
    return n;
}

/* A REALENUM holds a value when its mode is past the named words. */
int
pr_realenum_is_value(const param_desc *d, int mode)
{
    return mode >= pr_nwords(d->words);
}

param_value
params_number(const param_desc *d, double x)
{
    param_value v = {x, d->type == SD_PT_REALENUM ? pr_nwords(d->words) : 0};
    return v;
}

int
params_is_changed(const sd_params *p, const param_desc *d)
{
    param_value v, def;
    params_load(p, d, &v);
    pr_default_value(d, &def);
    switch (d->type) {
    case SD_PT_INT:
    case SD_PT_REAL:
        return v.x != def.x;
    case SD_PT_ENUM:
        return v.mode != def.mode;
    default:
        if (v.mode != def.mode)
            return 1;
        return pr_realenum_is_value(d, v.mode) && v.x != def.x;
    }
}

/* ===================== Lookup ===================== */

int
sd_edit_distance(const char *a, const char *b)
{
    return sd_edit_distance_max(a, b, 63);
}

/* The distance is at least the difference in length, and the smallest
 * entry of a row never decreases from one row to the next (each entry is
 * at least an entry of the row before: a transposition's d[i-2][j-2] + 1
 * is at least d[i-1][j-1]), so a row whose entries all exceed max ends
 * the computation.  The command fuzzer spent a tenth of its time in the
 * full table for unknown words. */
int
sd_edit_distance_max(const char *a, const char *b, int max)
{
    size_t la = strlen(a), lb = strlen(b);
    if (max > 63)
        max = 63;
    if (la > 63 || lb > 63)
        return 64 < max + 1 ? 64 : max + 1;
    if ((la > lb ? la - lb : lb - la) > (size_t)max)
        return max + 1;
    int dmat[64][64];
    for (size_t i = 0; i <= la; i++)
        dmat[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        dmat[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        for (size_t j = 1; j <= lb; j++) {
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int best = dmat[i - 1][j] + 1;
            if (dmat[i][j - 1] + 1 < best)
                best = dmat[i][j - 1] + 1;
            if (dmat[i - 1][j - 1] + cost < best)
                best = dmat[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]
                && dmat[i - 2][j - 2] + 1 < best)
                best = dmat[i - 2][j - 2] + 1;
            dmat[i][j] = best;
        }
        int lo = dmat[i][0];
        for (size_t j = 1; j <= lb; j++)
            if (dmat[i][j] < lo)
                lo = dmat[i][j];
        if (lo > max)
            return max + 1;
    }
    return dmat[la][lb] <= max ? dmat[la][lb] : max + 1;
}

/* The name of entry i of a table of structs. */
static const char *
name_at(const sd_names *t, size_t i)
{
    return *(const char *const *)((const char *)t->base + i * t->stride + t->off);
}

const char *
sd_names_suggest(const sd_names *t, const char *name)
{
    const char *best = NULL;
    int bestd = 1 << 30;
    /* Close enough: at most a third of the name, and at least one edit. */
    size_t len = strlen(name);
    int limit = (int)(len / 3 + 1);
    if (len == 0)
        return NULL;          /* "" is one edit from every one-letter name */
    for (size_t i = 0; i < t->n; i++) {
        int dd = sd_edit_distance_max(name, name_at(t, i), limit);
        if (dd < bestd) {
            bestd = dd;
            best = name_at(t, i);
        }
    }
    return (best != NULL && bestd <= limit) ? best : NULL;
}

long
sd_names_lookup(const sd_names *t, const char *name, sd_err *err)
{
    size_t len = strlen(name);
    long hit = -1;
    int nhits = 0;
    char cands[200] = "";

    for (size_t i = 0; i < t->n; i++)
        if (strcmp(name_at(t, i), name) == 0)
            return (long)i;
    if (len > 0)
        for (size_t i = 0; i < t->n; i++)
            if (strncmp(name_at(t, i), name, len) == 0) {
                hit = (long)i;
                if (nhits++ > 0)
                    strncat(cands, ", ", sizeof cands - strlen(cands) - 1);
                strncat(cands, name_at(t, i), sizeof cands - strlen(cands) - 1);
            }
    if (nhits == 1)
        return hit;
    if (nhits > 1) {
        sd_err_set(err, SD_EAMBIG, "ambiguous %s '%s', could be: %s", t->what, name, cands);
        return -1;
    }
    const char *s = sd_names_suggest(t, name);
    if (len == 0)
        sd_err_set(err, SD_ENOTFOUND, "empty %s name (see '%s')", t->what, t->hint);
    else if (s != NULL)
        sd_err_set(err, SD_ENOTFOUND, "unknown %s '%s'; did you mean '%s'?", t->what, name, s);
    else
        sd_err_set(err, SD_ENOTFOUND, "unknown %s '%s' (see '%s')", t->what, name, t->hint);
    return -1;
}

static sd_names
params_names(void)
{
    sd_names t = {params_table, params_count, sizeof params_table[0],
                  offsetof(param_desc, name), "parameter", "show"};
    return t;
}

const char *
params_suggest(const char *name)
{
    sd_names t = params_names();
    return sd_names_suggest(&t, name);
}

const param_desc *
params_lookup(const char *name, sd_err *err)
{
    sd_names t = params_names();
    long i = sd_names_lookup(&t, name, err);
    return i < 0 ? NULL : &params_table[i];
}

/* ===================== Hash ===================== */

unsigned
params_stage_inputs(unsigned stage)
{
    /* The upstream results each stage's builder reads (see params.h). */
    const unsigned tables = SD_ST_GEOM | SD_ST_MESH | SD_ST_CONTACT;
    switch (stage) {
    case SD_ST_GEOM: return SD_ST_GEOM;
    case SD_ST_MESH: return SD_ST_GEOM | SD_ST_MESH;
    case SD_ST_CONTACT: return SD_ST_GEOM | SD_ST_CONTACT;
    case SD_ST_MODEL: return tables | SD_ST_MODEL;
    case SD_ST_TRAJ: return tables | SD_ST_TRAJ;
    case SD_ST_ANALYSIS: return tables | SD_ST_ANALYSIS;
    case SD_ST_STUDY: return SD_ST_GEOM | SD_ST_MESH | SD_ST_STUDY;
    case SD_ST_DISPLAY: return SD_ST_DISPLAY;
    default: return 0;
    }
}

uint64_t
params_stage_key(const sd_params *p, unsigned stage)
{
    uint64_t h = params_hash(p, params_stage_inputs(stage));
    return sd_hash_bytes(h, &stage, sizeof stage);
}

uint64_t
params_hash(const sd_params *p, unsigned mask)
{
    uint64_t h = SD_HASH_INIT;
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        if ((d->stages & mask) == 0 || (d->late && !params_is_changed(p, d)))
            continue;
        param_value v;
        params_load(p, d, &v);
        /* Hash the canonical value: a REALENUM word ignores the stale number. */
        if (d->type == SD_PT_REALENUM && !pr_realenum_is_value(d, v.mode))
            v.x = 0.0;
        h = sd_hash_bytes(h, d->name, strlen(d->name));
        h = sd_hash_bytes(h, &v.x, sizeof v.x);
        h = sd_hash_bytes(h, &v.mode, sizeof v.mode);
    }
    return h;
}
