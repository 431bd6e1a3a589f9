/* commands.c - the command table (see commands.h): one entry per command
 * file, alphabetically.  The top of the command files: it names every
 * cmd-*.c entry and nothing names it but main (which hands it to the
 * session as s->cmds) and the tests; whoever reads the table reads it
 * there, so that no command file depends on another through it. */
#include <config.h>
#include "commands.h"

#include <stddef.h>

extern const struct cmd_entry cmd_bifurcation_entry;
extern const struct cmd_entry cmd_echo_entry;
extern const struct cmd_entry cmd_save_entry;
extern const struct cmd_entry cmd_spectrum_entry;
extern const struct cmd_entry cmd_poincare_entry;
extern const struct cmd_entry cmd_phase_entry;
extern const struct cmd_entry cmd_transient_entry;
extern const struct cmd_entry cmd_state_entry;
extern const struct cmd_entry cmd_start_entry;
extern const struct cmd_entry cmd_run_entry;
extern const struct cmd_entry cmd_period_entry;
extern const struct cmd_entry cmd_lyap_entry;
extern const struct cmd_entry cmd_orbit_entry;
extern const struct cmd_entry cmd_continue_entry;
extern const struct cmd_entry cmd_continue2_entry;
extern const struct cmd_entry cmd_branches_entry;
extern const struct cmd_entry cmd_impacts_entry;
extern const struct cmd_entry cmd_ic_entry;
extern const struct cmd_entry cmd_export_entry;
extern const struct cmd_entry cmd_friction_entry;
extern const struct cmd_entry cmd_gear_entry;
extern const struct cmd_entry cmd_geometry_entry;
extern const struct cmd_entry cmd_help_entry;
extern const struct cmd_entry cmd_history_entry;
extern const struct cmd_entry cmd_impact_entry;
extern const struct cmd_entry cmd_loadshare_entry;
extern const struct cmd_entry cmd_map_entry;
extern const struct cmd_entry cmd_basins_entry;
extern const struct cmd_entry cmd_meshforce_entry;
extern const struct cmd_entry cmd_pause_entry;
extern const struct cmd_entry cmd_plot_entry;
extern const struct cmd_entry cmd_quit_entry;
extern const struct cmd_entry cmd_reading_entry;
extern const struct cmd_entry cmd_reset_entry;
extern const struct cmd_entry cmd_set_entry;
extern const struct cmd_entry cmd_show_entry;
extern const struct cmd_entry cmd_source_entry;
extern const struct cmd_entry cmd_stiffness_entry;
extern const struct cmd_entry cmd_sweep_entry;
extern const struct cmd_entry cmd_view_entry;
extern const struct cmd_entry cmd_cd_entry;
extern const struct cmd_entry cmd_output_entry;
extern const struct cmd_entry cmd_pwd_entry;
extern const struct cmd_entry cmd_system_entry;
extern const struct cmd_entry cmd_timer_entry;

const struct cmd_entry *const cmd_table[] = {
    &cmd_basins_entry,
    &cmd_bifurcation_entry,
    &cmd_branches_entry,
    &cmd_cd_entry,
    &cmd_continue_entry,
    &cmd_continue2_entry,
    &cmd_echo_entry,
    &cmd_export_entry,
    &cmd_friction_entry,
    &cmd_gear_entry,
    &cmd_geometry_entry,
    &cmd_help_entry,
    &cmd_history_entry,
    &cmd_ic_entry,
    &cmd_impact_entry,
    &cmd_impacts_entry,
    &cmd_loadshare_entry,
    &cmd_lyap_entry,
    &cmd_map_entry,
    &cmd_meshforce_entry,
    &cmd_orbit_entry,
    &cmd_output_entry,
    &cmd_pause_entry,
    &cmd_period_entry,
    &cmd_phase_entry,
    &cmd_plot_entry,
    &cmd_poincare_entry,
    &cmd_pwd_entry,
    &cmd_quit_entry,
    &cmd_reading_entry,
    &cmd_reset_entry,
    &cmd_run_entry,
    &cmd_save_entry,
    &cmd_set_entry,
    &cmd_show_entry,
    &cmd_source_entry,
    &cmd_spectrum_entry,
    &cmd_start_entry,
    &cmd_state_entry,
    &cmd_stiffness_entry,
    &cmd_sweep_entry,
    &cmd_system_entry,
    &cmd_timer_entry,
    &cmd_transient_entry,
    &cmd_view_entry,
    NULL
};
