/* cmd-geometry.c - geometry: radii, line of action, meshing positions, timing. */
#include <config.h>
#include <math.h>
#include "cmd.h"
#include "session.h"

static enum cmd_retval
cmd_geometry_exec(struct session *s, const struct cmd_args *a)
{
    char **argv = a->argv;
    const geom_pair *g = sess_geom(s);
    FILE *o = s->out;
    (void)argv;

    fprintf(o, "gear pair %d/%d, module %g mm, alpha0 %g deg, ha* %g, c* %g, rho* %.5f\n",
            g->z[0], g->z[1], g->m * 1e3, g->alpha0 * 180 / M_PI, g->ha, g->cs, g->rho_star);
    fprintf(o, "%-28s %12s %12s\n", "", "pinion", "gear");
    fprintf(o, "%-28s %12.5f %12.5f\n", "pitch radius r (mm)", g->r[0] * 1e3, g->r[1] * 1e3);
    fprintf(o, "%-28s %12.5f %12.5f\n", "base radius rb (mm)", g->rb[0] * 1e3, g->rb[1] * 1e3);
    fprintf(o, "%-28s %12.5f %12.5f\n", "addendum radius ra (mm)", g->ra[0] * 1e3,
            g->ra[1] * 1e3);
    fprintf(o, "%-28s %12.5f %12.5f\n", "root radius rf (mm)", g->rf[0] * 1e3, g->rf[1] * 1e3);
    fprintf(o, "%-28s %12.7f %12.7f\n", "half tooth angle alpha2", g->alpha2[0], g->alpha2[1]);
    fprintf(o, "centre distance a         %.5f mm\n", g->a * 1e3);
    fprintf(o, "base pitch pb             %.5f mm\n", g->pb * 1e3);
    fprintf(o, "line of action N1N2       %.5f mm\n", g->N1N2 * 1e3);
    fprintf(o, "path of contact           %.5f mm\n", (g->s[GEOM_MO] - g->s[GEOM_MI]) * 1e3);
    fprintf(o, "contact ratio eps_m       %.6f\n", g->eps_m);
    /* The offset the model uses: the geometry's, or 0 with backside_phase zero. */
    fprintf(o, "back-side phase offset    %.5f\n",
            s->params.backside_phase == SD_BSPHASE_ZERO ? 0.0 : g->dphi_k);

    fprintf(o, "\n%-4s %10s %9s %10s %10s %10s %10s %10s %10s\n", "pos", "s (mm)", "zeta",
            "t-t_Mi (T)", "r_p (mm)", "alpha_p(d)", "r_g (mm)", "alpha1_p", "alpha1_g");
    for (int i = 0; i < GEOM_NPOS; i++) {
        double sp = g->s[i];
        fprintf(o, "%-4s %10.5f %9.5f %10.5f %10.3f %10.3f %10.3f %10.4f %10.4f\n",
                geom_pos_names[i], sp * 1e3, geom_zeta(g, sp),
                (sp - g->s[GEOM_MI]) / g->pb, geom_contact_radius(g, 0, sp) * 1e3,
                geom_pressure_angle(g, 0, sp) * 180 / M_PI, geom_contact_radius(g, 1, sp) * 1e3,
                geom_alpha1(g, 0, sp), geom_alpha1(g, 1, sp));
    }

    double T = geom_mesh_period(g, s->params.speed);
    fprintf(o, "\ncycle timing at %g rpm (pinion):\n", s->params.speed);
    fprintf(o, "  mesh period T                    %12.3f us\n", T * 1e6);
    fprintf(o, "  meshing cycle Mi->Mo  eps_m T    %12.3f us\n", g->eps_m * T * 1e6);
    fprintf(o, "  double-tooth zone  (eps_m-1) T   %12.3f us  (Mi->A and C->Mo)\n",
            (g->eps_m - 1) * T * 1e6);
    fprintf(o, "  single-tooth zone  (2-eps_m) T   %12.3f us  (A->C)\n", (2 - g->eps_m) * T * 1e6);
    fprintf(o, "  pitch point        t_P - t_Mi    %12.3f us\n",
            (g->s[GEOM_P] - g->s[GEOM_MI]) / g->pb * T * 1e6);
    return CMD_OK;
}

const struct cmd_entry cmd_geometry_entry = {
    .name = "geometry",
    .alias = "geom",
    .args = "",
    .help = "radii, line of action, contact ratio, meshing positions, cycle timing",
    .longhelp =
        "Prints the involute geometry of the current pair: radii, base pitch,\n"
        "line of action, contact ratio eps_m and the meshing positions along\n"
        "the line of action (Mi meshing-in, A end of the first double-tooth\n"
        "zone, P pitch point, C start of the second double-tooth zone, Mo\n"
        "meshing-out) with zeta = s/pb, then the meshing-cycle durations at\n"
        "the current `speed`.",
    .min_args = 0, .max_args = 0,
    .exec = cmd_geometry_exec
};
