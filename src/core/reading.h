/*
 * reading.h - readings of the impact model: named, documented sets of model
 * switches (MODEL.md 6.6).
 *
 * The paper leaves several choices of its impact model open (restitution,
 * the hysteresis damping law, the contact law's exponent and scale, the
 * damping kept during an impact, the back-side rule, ...).  A reading is one
 * coherent set of those choices under a name, with a one-line summary and
 * its physical reasons.  Each reading sets every switch of the list below,
 * by name and value text, through the parameter registry (params_lookup,
 * params_parse, params_store), so applying one reading after another gives
 * the state that applying it to the defaults gives:
 *
 *   impacts restitution damping_law contact_index impact_damping pulse_scale
 *   backside backside_phase xi_factor lsr mesh_stiffness kratio kamp
 *   friction preload restitution_law capture_rule
 *
 * (the "model" group minus the operating point Fm omega xi eps D phase0,
 * plus friction, which enters the equation of motion, and preload, which
 * the switching-impact diagnostics read).  The operating point, the gear,
 * the numerics and the display are never touched by a reading.
 *
 * The current reading is derived from the parameters, never stored:
 * reading_match returns the reading whose switches all hold their values in
 * p, or NULL ("custom"); reading_nearest and reading_diffs say which reading
 * is closest and where p departs from it.  So nothing can go stale after a
 * `set`.
 *
 * Adding a reading: one entry in reading_table (reading.c) with every
 * switch, and its reasons in MODEL.md 6.6.  Adding a switch: append it to
 * reading_switches and give it a value in every entry (the unit test
 * tests/unit/test-reading checks both).  The names "list" and "show" are
 * taken by the `reading` command and cannot name a reading.
 */
#ifndef SD_READING_H
#define SD_READING_H

#include <stddef.h>
#include "sd.h"
#include "params.h"

#define READING_MAX_SET 24    /* switches a reading may set (room to grow) */

/* One switch of a reading: a registry name and a value as `set` takes it. */
typedef struct reading_set {
    const char *param;        /* exact registry name */
    const char *value;        /* value text (no unit: every switch is dimensionless) */
} reading_set;

typedef struct reading {
    const char *name;         /* as typed: `reading NAME` */
    const char *summary;      /* one line */
    const char *reason;       /* why, in physical terms: lines ending in '\n' */
    reading_set set[READING_MAX_SET]; /* every switch; ends at param == NULL */
    const char *count;        /* what the paper's "consecutive boundary impacts"
                                 are taken to be: a family of reading_counts */
} reading;

/* The count families of MODEL.md 7.1 a reading may name, NULL-terminated,
 * with a one-line meaning each (reading_count_help). */
extern const char *const reading_counts[];
const char *reading_count_help(const char *count);

/* The shipped readings, in display order (reading_table[0] is `default`). */
extern const reading reading_table[];
extern const size_t reading_count;

/* The switches every reading sets, NULL-terminated. */
extern const char *const reading_switches[];
extern const size_t reading_nswitches;

/* 1 when param (an exact registry name) is one of reading_switches. */
int reading_is_switch(const char *param);

/* Find a reading by exact name or unique prefix.  On failure NULL, and err
 * says why (SD_EAMBIG listing candidates, SD_ENOTFOUND with a suggestion). */
const reading *reading_lookup(const char *name, sd_err *err);
/* Nearest reading name to a misspelling (the rule of params_suggest), or
 * NULL if nothing is close. */
const char *reading_suggest(const char *name);

/* Apply r to *p, all or nothing: every switch is parsed and stored on a
 * copy, and *p changes only when all succeeded and every switch of
 * reading_switches was set exactly once. */
int reading_apply(const reading *r, sd_params *p, sd_err *err);

/* One switch where the parameters depart from a reading. */
typedef struct reading_diff {
    const param_desc *d;      /* the switch */
    param_value have;         /* its value in the parameters */
    param_value want;         /* its value in the reading */
} reading_diff;

/* The switches of r whose values in p differ from r's (skip: a parameter
 * name left out of the comparison, or NULL).  Fills out[0..max) in the
 * order of r and returns the full count; -1 (err set) when r itself does
 * not parse. */
int reading_diffs(const reading *r, const sd_params *p, const char *skip, reading_diff *out,
                  int max, sd_err *err);

/* The reading that p holds exactly (ignoring skip when not NULL), or NULL. */
const reading *reading_match(const sd_params *p);
const reading *reading_match_skip(const sd_params *p, const char *skip);
/* The reading with the fewest differing switches (the first of equals);
 * *ndiff gets that count when not NULL. */
const reading *reading_nearest(const sd_params *p, const char *skip, int *ndiff);

/* One line for the current reading: "default", or "custom, nearest
 * default, differs in: restitution 0.9 (default: 0.8), ..." (values in the
 * display format of `show`). */
void reading_describe(const sd_params *p, char *buf, size_t n);
/* A short label: "default", or "custom (nearest default)"; with swept a
 * parameter name, the comparison leaves it out and, when it is a switch,
 * ", SWEPT swept" is added. */
void reading_label(const sd_params *p, const char *swept, char *buf, size_t n);

#endif /* SD_READING_H */
