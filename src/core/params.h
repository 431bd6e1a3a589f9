/*
 * params.h - the parameter set of a spurdyn session and its registry.
 *
 * sd_params is a plain value type: copy it to try a change, and keep the copy
 * only when every step succeeded (this is how `set` is all or nothing).  All
 * dimensional values are stored in SI units (m, rad, Pa, kg m^2, W, Pa s),
 * except `speed`, which is kept in r/min as the model writes n_p.  The
 * registry (params_table) describes every parameter: group, type, display
 * unit, accepted input units, range, default, meaning, and the pipeline
 * stages that read it (params_hash builds the stage cache keys from that).
 * No I/O, no globals but the constant registry.
 */
#ifndef SD_PARAMS_H
#define SD_PARAMS_H

#include <stddef.h>
#include <stdint.h>
#include "sd.h"

/* Enumerated settings (the registry lists their spellings in this order). */
enum { SD_OFF = 0, SD_ON = 1 };
enum { SD_IMPACTS_OFF, SD_IMPACTS_BOUNDARY, SD_IMPACTS_FULL };
enum { SD_DL_PAPER, SD_DL_HC, SD_DL_LN, SD_DL_FLORES, SD_DL_HUGUO };
enum { SD_LSR_LINEAR, SD_LSR_STIFFNESS, SD_LSR_COUPLED };
enum { SD_BACKSIDE_DYNAMIC, SD_BACKSIDE_LITERAL };
enum { SD_BSPHASE_DERIVED, SD_BSPHASE_ZERO };
enum { SD_RL_FIXED, SD_RL_VISCOUS };
enum { SD_CAP_DYNAMIC, SD_CAP_LOAD };
enum { SD_KW_TABLE, SD_KW_CONSTANT, SD_KW_SINE, SD_KW_SQUARE };
enum { SD_METHOD_RK4, SD_METHOD_RKF45, SD_METHOD_RK8PD };
enum { SD_ISTEP_GRADED, SD_ISTEP_PLAIN };
enum { SD_CHARSET_AUTO, SD_CHARSET_BRAILLE, SD_CHARSET_ASCII };
enum { SD_FIGSTYLE_PAPER, SD_FIGSTYLE_SCREEN };
/* Modes of the "value or word" parameters (tip_radius, backlash, impact_k). */
enum { SD_TIP_DERIVED = 0, SD_TIP_VALUE = 1 };
enum { SD_BACKLASH_UNSET = 0, SD_BACKLASH_VALUE = 1 };
enum { SD_IMPK_EVENT = 0, SD_IMPK_MI = 1, SD_IMPK_VALUE = 2 };
enum { SD_TORQUE_DERIVED = 0, SD_TORQUE_VALUE = 1 };
enum { SD_STE_UNSET = 0, SD_STE_VALUE = 1 };
enum { SD_CMESH_RATIO = 0, SD_CMESH_VALUE = 1 };
enum { SD_UNITS_DIMENSIONLESS, SD_UNITS_ENGINEERING };
enum { SD_MAP_DIMENSIONLESS, SD_MAP_OPERATING };
enum { SD_INERTIA_GIVEN, SD_INERTIA_SOLID };

typedef struct sd_params {
    /* gear */
    int z1, z2;               /* teeth: pinion (driver), gear */
    double module;            /* m */
    double alpha;             /* pressure angle alpha0, rad */
    double face1, face2;      /* face widths B, m */
    double E1, E2;            /* Young's moduli, Pa */
    double nu1, nu2;          /* Poisson's ratios */
    double I1, I2;            /* polar inertias, kg m^2 */
    double addendum_coef;     /* ha*, in modules */
    double clearance_coef;    /* c*, in modules */
    int tip_mode;             /* SD_TIP_DERIVED or SD_TIP_VALUE */
    double tip_radius;        /* rho*, in modules (used when tip_mode is VALUE) */
    double hub_ratio;         /* r_int / r_f */
    double coupling;          /* kappa, adjacent-tooth coupling, 0..1 */
    int backlash_mode;        /* SD_BACKLASH_UNSET or SD_BACKLASH_VALUE */
    double backlash;          /* total backlash along the LOA, m */
    /* operating point */
    double speed;             /* pinion speed n_p, r/min */
    double power;             /* transmitted power, W */
    /* lubricant */
    double viscosity;         /* inlet dynamic viscosity, Pa s */
    double roughness;         /* composite RMS roughness, m */
    int friction;             /* SD_ON / SD_OFF */
    /* model (dimensionless) */
    double Fm;                /* mean load coefficient */
    double omega;             /* mesh frequency ratio */
    double xi;                /* damping ratio */
    double eps;               /* transmission error amplitude */
    double D;                 /* dimensionless half backlash */
    double phase0;            /* mesh phase at tau = 0, [0,1) */
    int impacts;              /* SD_IMPACTS_* */
    double restitution;       /* e */
    int damping_law;          /* SD_DL_* */
    double contact_index;     /* n of the contact law */
    double impact_damping;    /* c_v */
    double pulse_scale;       /* a_S1 */
    int lsr;                  /* SD_LSR_* */
    int xi_factor;            /* c_xi, 1 (as printed) or 2 (textbook) */
    int backside;             /* SD_BACKSIDE_* */
    int backside_phase;       /* SD_BSPHASE_* */
    int mesh_stiffness;       /* SD_KW_* */
    double kratio;            /* square wave double/single ratio */
    double kamp;              /* sine wave relative amplitude */
    int restitution_law;      /* SD_RL_*: restitution fixed or from the mesh damping */
    int capture_rule;         /* SD_CAP_*: when an impact episode may end in a capture */
    /* impact studies */
    int impact_k_mode;        /* SD_IMPK_* */
    double impact_k;          /* N/m (used when impact_k_mode is VALUE) */
    int preload;              /* SD_ON / SD_OFF */
    /* numerics */
    int steps;                /* RK4 steps per forcing period */
    int transient;            /* forcing periods discarded */
    int keep;                 /* forcing periods kept */
    double tol;               /* rkf45/rk8pd error tolerance */
    double period_tol;        /* period detection tolerance (units of D) */
    double lyap_tol;          /* exponent threshold per unit tau */
    int method;               /* SD_METHOD_* */
    int impact_steps;         /* SD_ISTEP_*: rk4 at the ends of impact episodes */
    double x0, v0;            /* initial state */
    int table_size;           /* mesh-phase table nodes per period */
    /* display */
    int charset;              /* SD_CHARSET_* */
    int plot_height;          /* text plot rows inside the frame (0: from the width) */
    /* numerics, listed last (it changes no result) */
    int mem_limit;            /* MiB a run may allocate (checked before it starts) */
    /* display, after mem_limit for the same reason */
    int figure_style;         /* SD_FIGSTYLE_*: gnuplot figures sized for print or screen */
    /* Added after the file formats (param_desc.late): the operating point
     * and real masses (MODEL.md 6.7). */
    int mapping;              /* SD_MAP_*: omega, Fm, eps set, or from speed, torque, ste */
    int torque_mode;          /* SD_TORQUE_DERIVED (power/speed) or SD_TORQUE_VALUE */
    double torque;            /* pinion torque T_p, N m (used when torque_mode is VALUE) */
    int ste_mode;             /* SD_STE_UNSET or SD_STE_VALUE */
    double ste;               /* static transmission error amplitude e_a, m */
    int inertia;              /* SD_INERTIA_*: I1, I2 as given, or of solid blanks */
    double density;           /* blank density for inertia solid, kg/m^3 */
    int cmesh_mode;           /* SD_CMESH_RATIO (xi as set) or SD_CMESH_VALUE */
    double cmesh;             /* mesh damping C, N s/m (mapping operating: xi follows) */
    int units;                /* SD_UNITS_*: results in the model's units only, or also
                                 in um, m/s, N, s (display) */
} sd_params;

/* Pipeline stages (bit masks).  A parameter's tags in the registry are
 * exactly the stages whose builders read it from sd_params; that one
 * declaration is the truth every cache key is derived from (params_stage_key:
 * the pipeline stages, the session's model, the sweep keys).  A stage also
 * sees what the upstream results it reads were built from
 * (params_stage_inputs).  model_build copies every dynamic input into the
 * model, so those carry SD_ST_MODEL; SD_ST_TRAJ and SD_ST_ANALYSIS then say
 * which of them the trajectory's integration and its analysis (period,
 * exponent, impact counts of a sweep point) depend on. */
enum {
    SD_ST_GEOM = 1u << 0,     /* geom_compute: radii, line of action, meshing positions */
    SD_ST_MESH = 1u << 1,     /* stiff_init, mesh_build_stiffness: k(phi) tables, k_av, m_e */
    SD_ST_CONTACT = 1u << 2,  /* fric_op_init, mesh_build_contact: L, friction, h(phi) */
    SD_ST_MODEL = 1u << 3,    /* model_build: the dimensionless model */
    SD_ST_TRAJ = 1u << 4,     /* the integration: states and events of a trajectory */
    SD_ST_ANALYSIS = 1u << 5, /* period, exponent, transient, impact counts */
    SD_ST_STUDY = 1u << 6,    /* dimensional impact / meshing-cycle studies */
    SD_ST_DISPLAY = 1u << 7   /* presentation only */
};

enum { SD_PT_INT, SD_PT_REAL, SD_PT_ENUM, SD_PT_REALENUM };

/* Physical dimensions understood by the unit parser. */
enum {
    SD_DIM_NONE, SD_DIM_LENGTH, SD_DIM_ANGLE, SD_DIM_PRESSURE, SD_DIM_SPEED,
    SD_DIM_POWER, SD_DIM_VISCOSITY, SD_DIM_INERTIA, SD_DIM_STIFFNESS,
    SD_DIM_TORQUE, SD_DIM_DENSITY, SD_DIM_DAMPING,
    SD_DIM_COUNT
};

typedef struct param_desc {
    const char *name;         /* as typed by the user */
    const char *group;        /* gear, operating, lubricant, model, study, numerics, display */
    int type;                 /* SD_PT_* */
    size_t off;               /* offset of the int/double value in sd_params */
    size_t off_mode;          /* REALENUM: offset of the int mode */
    int dim;                  /* SD_DIM_* (REAL, REALENUM) */
    const char *unit;         /* display unit ("" dimensionless; "teeth" ...) */
    double lo, hi;            /* closed range in SI (INT, REAL, REALENUM value) */
    const char *const *words; /* ENUM / REALENUM spellings, NULL-terminated */
    double def;               /* default (SI); ENUM/REALENUM: index unless def_value */
    int def_mode;             /* REALENUM default mode */
    unsigned stages;          /* SD_ST_* read by */
    const char *help;         /* one line */
    int late;                 /* 1: added after the file formats; at its default
                                 it is neither hashed into a key nor written to
                                 a sweep file, so the keys and files of before
                                 hold (params_is_default) */
} param_desc;

/* A parsed value, before it is stored. */
typedef struct param_value {
    double x;                 /* number in SI (INT and REAL), or REALENUM value */
    int mode;                 /* ENUM index, or REALENUM mode */
} param_value;

extern const param_desc params_table[];
extern const size_t params_count;

/* Defaults: the reference pair and the model defaults. */
void params_default(sd_params *p);

/* Find a parameter by exact name or unique prefix.  On failure returns NULL,
 * fills err (SD_EAMBIG listing candidates, SD_ENOTFOUND with a suggestion). */
const param_desc *params_lookup(const char *name, sd_err *err);
/* The value x of d as a number: for a word-or-value parameter (torque,
 * backlash, ...) with the mode that makes it a value (a swept point). */
param_value params_number(const param_desc *d, double x);
/* Nearest parameter name to a misspelling, or NULL if nothing is close. */
const char *params_suggest(const char *name);

/* Parse text (with an optional unit suffix) into v; err names the parameter,
 * its allowed range and the value given. */
int params_parse(const param_desc *d, const char *text, param_value *v, sd_err *err);

/* 0 when text is exactly one finite decimal number (strtod's syntax without
 * its hexadecimal forms, nothing after it), stored in *x; else -1 and *x is
 * untouched.  Every numeric argument of a command goes through this, so that
 * `0x15` is refused everywhere as `set` refuses it. */
int params_parse_decimal(const char *text, double *x);
/* Store v.  A value that does not fit the parameter's type (an INT that is
 * not a finite number within int, an ENUM or REALENUM mode that names no
 * word) is refused with SD_EINVAL and nothing is stored: a word index read
 * from a file must never index the word table.  Range limits are not
 * checked here (params_check_value). */
int params_store(sd_params *p, const param_desc *d, const param_value *v);
/* SD_OK when v is a value params_parse could have produced: for INT an
 * integer in [lo, hi], for REAL a finite number in [lo, hi], for ENUM a
 * word's index, for REALENUM a word's index or the value mode with x in
 * [lo, hi]; else SD_EINVAL naming the parameter.  For readers of stored
 * values (sweep files). */
int params_check_value(const param_desc *d, const param_value *v, sd_err *err);
void params_load(const sd_params *p, const param_desc *d, param_value *v);
/* Reset one parameter to its default. */
void params_reset_one(sd_params *p, const param_desc *d);
/* 1 when the stored value differs from the default. */
int params_is_changed(const sd_params *p, const param_desc *d);

/* Format a value in the display unit (without the unit), "%.10g" style. */
void params_format_value(const param_desc *d, const param_value *v, char *buf, size_t n);
void params_format(const sd_params *p, const param_desc *d, char *buf, size_t n);
void params_format_default(const param_desc *d, char *buf, size_t n);
/* The allowed values in words: "an integer in [12, 400] (teeth)" etc. */
void params_format_range(const param_desc *d, char *buf, size_t n);

/* Units accepted for a dimension, space separated (for help). */
const char *params_units(int dim);
/* Convert a number given in unit u of dimension dim to SI; -1 unknown unit. */
int params_unit_factor(int dim, const char *u, double *factor);

/* 64-bit FNV-1a hash of the parameters read by any stage in mask. */
uint64_t params_hash(const sd_params *p, unsigned mask);
/* The stages (mask) whose parameters reach the result of stage (one
 * SD_ST_* bit): the stage itself and the upstream results its builder
 * reads.  geometry: G; stiffness tables: G M; contact tables: G C (the
 * contact builder reads the geometry, and what it reads of the stiffness
 * model when lsr is not linear is tagged C);
 * model: G M C MO; trajectory: G M C T; analysis: G M C A; studies: G M S;
 * display: DI.  0 for an unknown stage. */
unsigned params_stage_inputs(unsigned stage);
/* The cache key of stage's result: params_hash over params_stage_inputs,
 * tagged with the stage. */
uint64_t params_stage_key(const sd_params *p, unsigned stage);

/* Optimal-string-alignment distance between two names (for suggestions).
 * sd_edit_distance_max gives it when it is at most max (0..63), else max + 1,
 * stopping as soon as that is certain. */
int sd_edit_distance(const char *a, const char *b);
int sd_edit_distance_max(const char *a, const char *b, int max);

/* A table of structs with a name member, as the registry and the readings
 * are: entry i's name is the const char * at base + i stride + off.  what
 * names the kind in messages ("parameter"), hint the command that lists
 * them ("show"). */
typedef struct sd_names {
    const void *base;
    size_t n, stride, off;
    const char *what, *hint;
} sd_names;
/* Nearest name to a misspelling (at most a third of its length in edits,
 * and at least one), or NULL. */
const char *sd_names_suggest(const sd_names *t, const char *name);
/* Index of name (exact, or a unique prefix), or -1 with err set: SD_EAMBIG
 * listing the candidates, SD_ENOTFOUND with a suggestion. */
long sd_names_lookup(const sd_names *t, const char *name, sd_err *err);

#endif /* SD_PARAMS_H */
