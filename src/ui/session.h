/*
 * session.h - the state of one spurdyn session, owned by main() and passed to
 * every command.  It is the single owner of long-lived objects (parameters,
 * derived results, the gnuplot handle, ...); sess_free releases them in
 * reverse order of creation.  Reporting: commands print results on s->out
 * and errors through sess_error, which flushes s->out first so batch logs
 * keep their order, and prefixes "FILE:LINE: " when input is not the
 * interactive prompt (else "error: ").
 */
#ifndef SD_SESSION_H
#define SD_SESSION_H

#include <stdio.h>
#include <signal.h>
#include "core/params.h"
#include "interrupt.h"   /* sd_interrupted, which the commands poll */
#include "core/geometry.h"
#include "core/pipeline.h"
#include "core/model.h"
#include "core/trajectory.h"
#include "core/lyapunov.h"
#include "core/sweep.h"

#define SESS_MAX_NESTING 16   /* source files open at once */
#define SESS_HISTORY_MAX 1000 /* lines kept in memory and in the history file */
#define SESS_HISTORY_FILE_MAX (16L << 20) /* a larger history file is not loaded */
#define SESS_HISTORY_LINE 4096 /* bytes of a line kept for `history` (longer: cut, "...") */
/* Lines read from files that other files source (nesting level 2 and
 * deeper), per top-level file: past it every file stops. */
#define SESS_MAX_SOURCED_LINES 100000
#define SESS_MAX_TABLES 32    /* result tables kept for `export` (one per declared result) */

struct table;
struct sess_cont;
struct afile;

/* The sweeps of a session: the current sweep, the point cache of every
 * sweep run or loaded (up to 256 MB), the transitions of the current one,
 * and the buffers of the full-screen view's sweep pane.  the sweepui files fill
 * them; sess_free releases them. */
struct sess_sweeps {
    sweep *cur;               /* the current sweep, owned (NULL: none yet) */
    double refine;            /* its bisection tolerance, storage unit */
    sweep_cache *cache;       /* points of every sweep run or loaded, owned (NULL: none yet) */
    sweep_transition *tr;     /* transitions of cur, owned (NULL: not located) */
    size_t ntr;               /* their number */
    double tr_tol;            /* tolerance they were located with, storage unit */
    sd_pipeline pipe;         /* tables of a sweep whose base is not the session's */
    double *pane_x, *pane_y;  /* the view's sweep pane: points copied for one drawing, owned */
    size_t pane_cap;          /* their allocated length */
    struct map *map;          /* the current map, owned (NULL: none yet; mapui.h) */
    int map_show;             /* what its cells show (MAPUI_SHOW_*) */
    double *map_val;          /* the current map's kv or dte values, owned (NULL: none) */
    int map_val_show;         /* the view they are of */
    struct sweep_xstats *xs;  /* x statistics of a sweep's points (its DTE), owned, for the
                                 sweep of key xs_key with xs_ok points of result (NULL: none) */
    uint64_t xs_key;
    long xs_ok;
    struct basins *basins;    /* the current basins grid, owned (NULL: none; basinsui.h) */
};

/* Where the command being executed came from. */
struct sess_input {
    const char *name;         /* file name, "-c" or "<stdin>"; NULL at the prompt */
    int line;                 /* line number (1-based) of the command */
};

struct cmd_entry;

struct session {
    /* The command table (commands.h), set by whoever makes the session
     * (main, the tests): the session itself names no command. */
    const struct cmd_entry *const *cmds;
    sd_params params;         /* current parameters (SI) */
    sd_pipeline pipe;         /* cached tables of params (kept current by sess_commit_params) */
    FILE *out;                /* results: stdout */
    int interactive;          /* prompt, banner, history, completion */
    int batch;                /* -b: no prompt, banner, colour or full-screen view */
    int bail;                 /* -e: stop at the first failing command */
    int echo;                 /* -x: echo each command before its output */
    int jobs;                 /* -j: threads for sweeps (0 = all cores) */
    int lanes;                /* --lanes: points a thread advances in lock-step
                                 (0: one at a time; SWEEP_LANES by default) */
    int shard_i, shard_n;     /* --shard=I/N (n = 0: no sharding) */
    int allow_shell;          /* --allow-shell: `!CMD` and `system` outside the prompt */
    int timer;                /* `timer on`: each command's time on stderr */
    struct afile *output;     /* `output FILE`: where s->out goes (NULL: none), owned */
    FILE *out_base;           /* s->out before `output FILE` (restored by `output`) */
    int nerr;                 /* failed commands so far */
    int quit;                 /* set by `quit` */
    int quit_status;          /* exit status requested by `quit` */
    int quit_given;           /* 1: `quit STATUS` named it; nerr was quit_nerr then */
    int quit_nerr;
    int depth;                /* source nesting depth */
    long src_lines;           /* lines read at depth >= 2 since the top-level file began */
    int src_over;             /* 1: SESS_MAX_SOURCED_LINES passed, every file stops */
    struct sess_input in;     /* the command being executed */
    char **hist;              /* executed lines, owned (ring of SESS_HISTORY_MAX) */
    size_t hist_n;            /* lines stored */
    size_t hist_total;        /* lines ever added (for numbering) */
    struct table *tables[SESS_MAX_TABLES]; /* last result of each table command, owned */
    char **replay;            /* state-changing command lines since start-up, owned */
    size_t nreplay, cap_replay;
    /* Dynamics. */
    model mdl;                /* dimensionless model of params (rebuilt when its key changes) */
    uint64_t mdl_key;         /* key of the model held (0: none) */
    unsigned long mdl_builds; /* models built (cheap; tables are never rebuilt for it) */
    traj tr;                  /* the trajectory, continued by `run` */
    int tr_dirty;             /* 1: restart from rest at the next run (reset) */
    char start_desc[96];      /* how the trajectory started: a start protocol's
                                 name ("rest", "state", "noimpact", "ramp in ...") */
    lyap_result lyap;         /* last exponent */
    int lyap_method;          /* 0 none, 1 Benettin, 2 variational */
    int64_t lyap_at;          /* traj_periods when it was computed */
    uint64_t lyap_key;        /* model key it was computed with */
    uint64_t lyap_warned_key; /* model key of the last adaptive-Benettin warning (0: none) */
    struct sess_sweeps sweeps; /* sweeps, their cache and transitions (sweepui.h) */
    struct sess_cont *cont;   /* the last orbit and the continuation branches, owned
                                 (NULL: none yet; contui.h) */
    struct progress *progress; /* the progress line of the running command (borrowed;
                                  progress.h), or NULL: dyn_lyap adds its stage */
};

/* 1 when results are given in engineering units too: under mapping
 * operating, or with `units engineering` (MODEL.md 6.7; lengths and forces
 * also need a backlash, times only the tables' w_n). */
static inline int
sess_units_eng(const struct session *s)
{
    return s->params.mapping == SD_MAP_OPERATING || s->params.units == SD_UNITS_ENGINEERING;
}


void sess_init(struct session *s);
void sess_free(struct session *s);
/* The same, for many short sessions in one process (the fuzz harnesses):
 * sess_init_tables takes over the mesh tables of *tables (left empty; NULL:
 * build them) and updates them to the defaults; sess_free_tables hands the
 * session's tables back to *tables, which the caller then owns. */
void sess_init_tables(struct session *s, sd_pipeline *tables);
void sess_free_tables(struct session *s, sd_pipeline *tables);

/* Report an error (counts it) or a warning, with the input prefix. */
void sess_error(struct session *s, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void sess_warn(struct session *s, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Replace the parameters after validating the gear pair and bringing the
 * cached tables up to date (only stale stages are recomputed); on failure
 * nothing changes and the reason is in err. */
int sess_commit_params(struct session *s, const sd_params *p, sd_err *err);

/* Bring the dimensionless model up to date with the parameters (the mesh
 * tables are already current); 0 or -1 after reporting an error. */
int sess_model(struct session *s);
/* The geometry of the session's parameters: the pipeline's geometry stage,
 * the one copy (always valid: sess_commit_params refuses a bad pair and
 * keeps the old one). */
/* An `output FILE` left open: its temporary removed, the text output
 * back where it was (sess_free; `output` ends it with cmd_output_end). */
void sess_output_abort(struct session *s);
const geom_pair *sess_geom(const struct session *s);

/* Keep t as the latest result of its name (replacing an older one; the
 * session takes ownership), and find a kept one by name (NULL if none; the
 * trajectory's tables are built on demand by dyn_find_table instead). */
void sess_keep_table(struct session *s, struct table *t);
struct table *sess_find_table(struct session *s, const char *name);

/* Remember a successful state-changing command for `save` (a full reset
 * forgets what came before); words the tokenizer would split are quoted.
 * sess_replay_line takes a line as it is (a "# ..." comment). */
void sess_replay_add(struct session *s, int argc, char **argv);
void sess_replay_line(struct session *s, const char *line);

/* The value of d in p as text that `set` reads back to the same bits:
 * in the display unit with the unit named ("5mm", the shortest of 10, 15
 * and 17 digits that is exact), else in the storage unit at 17 digits;
 * words as words. */
void sess_param_text(const sd_params *p, const param_desc *d, char *buf, size_t n);

/* Record for `save` what changed the parameters from before to now as one
 * canonical `set NAME=VALUE ...` (full names, exact values, registry
 * order; nothing when nothing changed), so a replay never depends on the
 * abbreviations typed, on a gear file, or on the keys of `view`. */
void sess_replay_params(struct session *s, const sd_params *before);

/* Record for `save` a run of n periods that was actually integrated
 * ("run [--from-rest] N"); n = 0 after a restart records the restart
 * itself ("ic X0 V0", the state a restart starts from), n = 0 otherwise
 * nothing. */
void sess_replay_run(struct session *s, int64_t n, int from_rest);

/* Remember an executed line for `history`. */
void sess_history_add(struct session *s, const char *line);

#endif /* SD_SESSION_H */
