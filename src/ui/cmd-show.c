/* cmd-show.c - show: parameters by group, changed ones, one, or derived. */
#include <config.h>
#include <string.h>
#include "cmd.h"
#include "format.h"
#include "session.h"
#include "core/reading.h"

static void
show_group(struct session *s, const char *group, int only_changed)
{
    int header = 0;
    for (size_t i = 0; i < params_count; i++) {
        const param_desc *d = &params_table[i];
        if (strcmp(d->group, group) != 0)
            continue;
        if (only_changed && !params_is_changed(&s->params, d))
            continue;
        if (!header) {
            fprintf(s->out, "%s:\n", group);
            header = 1;
            /* The reading the switches make up, worked out from them. */
            if (strcmp(group, "model") == 0) {
                char buf[1024];
                reading_describe(&s->params, buf, sizeof buf);
                fprintf(s->out, "  reading: %s\n", buf);
            }
        }
        fmt_param_row(s->out, &s->params, d);
    }
}

static void
show_convention(struct session *s)
{
    fprintf(s->out, "damping convention: x'' + c_xi*xi*x' with c_xi = %d (%s)\n",
            s->params.xi_factor,
            s->params.xi_factor == 1 ? "as printed in the paper" : "textbook 2*xi");
}

/* Quantities derived from the parameters and what the dimensionless point
 * means dimensionally. */
static void
show_derived(struct session *s)
{
    const sd_params *p = &s->params;
    const geom_pair *g = sess_geom(s);
    mesh_derived dv;
    mesh_derive(p, g, &s->pipe.mesh, &dv);

    fprintf(s->out, "contact ratio eps_m      %.6f\n", g->eps_m);
    fprintf(s->out, "base pitch pb            %.6f mm\n", g->pb * 1e3);
    fprintf(s->out, "equivalent mass m_e      %.6e kg\n", dv.m_e);
    if (p->torque_mode == SD_TORQUE_VALUE)
        fprintf(s->out, "pinion torque T_p        %.6f N m   (given, at %g rpm)\n", dv.torque,
                p->speed);
    else
        fprintf(s->out, "pinion torque T_p        %.6f N m   (at %g W, %g rpm)\n", dv.torque,
                p->power, p->speed);
    fprintf(s->out, "mesh force F = T_p/rb_p  %.6f N\n", dv.force);
    fprintf(s->out, "mesh period T            %.6f us\n", dv.T * 1e6);
    fprintf(s->out, "mesh frequency w_h       %.6e rad/s\n", dv.w_h);
    fprintf(s->out, "mean mesh stiffness k_av %.6e N/m (kappa %g)\n", dv.k_av, p->coupling);
    fprintf(s->out, "natural frequency w_n    %.6e rad/s\n", dv.omega_n);
    fprintf(s->out, "omega at this speed      %.6e (w_h/w_n)\n", dv.omega_here);
    fprintf(s->out, "speed meant by omega=%g  %.6e rpm\n", p->omega, dv.speed_of_omega);
    fprintf(s->out, "damping meant by xi=%g   C = %.6e N s/m (C = 2 m_e w_n xi)\n", p->xi, dv.C);
    fprintf(s->out, "damping the model applies C = %.6e N s/m (c_xi m_e w_n xi, its term c_xi xi "
            "x')\n", dv.C_model);
    if (dv.have_backlash) {
        fprintf(s->out, "half backlash D_c        %.6f um\n", dv.D_c * 1e6);
        fprintf(s->out, "load meant by Fm=%g     F_m = %.6g N (Fm k_av D_c)\n", p->Fm, dv.F_m);
        fprintf(s->out, "Fm at this power         %.6g (F/(k_av D_c))\n", dv.Fm_here);
        fprintf(s->out, "TE amplitude for eps=%g e_a = %.6g um\n", p->eps, dv.e_a * 1e6);
    } else {
        fprintf(s->out, "half backlash D_c        unset (set backlash to give Fm, eps, D a "
                        "dimensional meaning)\n");
    }
    if (p->mapping == SD_MAP_OPERATING)
        fprintf(s->out, "mapping operating        omega %.10g from %g rpm, Fm %.10g from %g N m, "
                "eps %.10g%s, xi %.10g%s (MODEL.md 6.7)\n", p->omega, p->speed, p->Fm,
                dv.torque, p->eps, p->ste_mode == SD_STE_VALUE ? " from static_te" : " as set",
                p->xi, p->cmesh_mode == SD_CMESH_VALUE ? " from mesh_damping" : " as set");
    show_convention(s);
}

/* What the pipeline holds, with its keys and counters. */
static void
show_cache(struct session *s)
{
    fprintf(s->out, "%-10s %-5s %-9s %8s %8s  %s\n", "stage", "held", "last", "computed",
            "reused", "key");
    for (int i = 0; i < PIPE_NSTAGES; i++) {
        const pipe_stage *st = pipe_stage_get(&s->pipe, i);
        fprintf(s->out, "%-10s %-5s %-9s %8lu %8lu  %016llx\n", st->name, st->held ? "yes" : "no",
                pipe_action_name(st->last), st->computed, st->reused,
                (unsigned long long)st->key);
    }
}

static const char *const show_words[] = {
    "changed", "derived", "cache", "all", "gear", "operating", "lubricant", "model", "study",
    "numerics", "display", NULL
};

static enum cmd_retval
cmd_show_exec(struct session *s, const struct cmd_args *a)
{
    int argc = a->argc;
    char **argv = a->argv;
    if (argc == 1) {
        fmt_param_header(s->out);
        for (int i = 0; fmt_groups[i] != NULL; i++)
            show_group(s, fmt_groups[i], 0);
        show_convention(s);
        return CMD_OK;
    }
    /* Resolve every word first: an ambiguous or unknown one prints nothing. */
    for (int i = 1; i < argc; i++) {
        const char *word;
        const param_desc *d;
        char msg[512];
        if (fmt_resolve(argv[i], show_words, &word, &d, msg, sizeof msg) == 0) {
            sess_error(s, "show: %s", msg);
            return CMD_ERROR;
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *w;
        const param_desc *d;
        char msg[512];
        if (fmt_resolve(argv[i], show_words, &w, &d, msg, sizeof msg) == 2) {
            fmt_param_row(s->out, &s->params, d);
            continue;
        }
        if (strcmp(w, "changed") == 0) {
            int nchanged = 0;
            for (size_t k = 0; k < params_count; k++)
                nchanged += params_is_changed(&s->params, &params_table[k]);
            if (nchanged == 0)
                fprintf(s->out, "nothing changed: every parameter has its default\n");
            for (int k = 0; fmt_groups[k] != NULL; k++)
                show_group(s, fmt_groups[k], 1);
        } else if (strcmp(w, "derived") == 0) {
            show_derived(s);
        } else if (strcmp(w, "cache") == 0) {
            show_cache(s);
        } else if (strcmp(w, "all") == 0) {
            for (int k = 0; fmt_groups[k] != NULL; k++)
                show_group(s, fmt_groups[k], 0);
        } else {
            show_group(s, w, 0);          /* the rest of show_words are groups */
            if (strcmp(w, "model") == 0)
                show_convention(s);
        }
    }
    return CMD_OK;
}

const struct cmd_entry cmd_show_entry = {
    .name = "show",
    .args = "[changed|derived|cache|GROUP|NAME]...",
    .help = "list parameters (value, unit, default, meaning) or derived values",
    .longhelp =
        "With no argument lists every parameter by group; a '*' marks values\n"
        "that differ from the default, and the model group starts with the\n"
        "current reading (see `reading`). `show changed` lists only those,\n"
        "`show GROUP` one group (gear operating lubricant model study\n"
        "numerics display), `show NAME` one parameter, and `show derived`\n"
        "the quantities that follow from them (contact ratio, m_e, k_av,\n"
        "omega_n, torque, mesh period, the dimensional meaning of the\n"
        "dimensionless point, the damping convention). `show cache` lists the\n"
        "cached stages (geometry, stiffness, contact tables) with their input\n"
        "keys and how often each was computed or reused. Words and names may\n"
        "be abbreviated to a prefix that is unique among both (`show de` is\n"
        "derived; `show ch` could be changed or charset and is refused).",
    .min_args = 0, .max_args = -1,
    .complete = CMPL_PARAM,
    .words = show_words,
    .exec = cmd_show_exec
};
