/*
 * view.h - the full-screen explorer behind `view` (ncurses, interactive
 * only).
 *
 * Four panes (phase portrait with the Poincare points marked, Poincare map,
 * force history, the current sweep) over a status line with the model
 * parameters and the motion type.  Keys select one of Fm, omega, xi, eps, D
 * and impacts and nudge it; every change goes through sess_commit_params,
 * and the trajectory then continues from where it is (natural
 * continuation) in slices of a few periods, with the keyboard polled
 * between slices, so the screen stays responsive.  The explorer only
 * draws: the numbers come from the core through the session, the sweep
 * pane's from sweepui_pane.  The screen itself belongs to tplot-curses.c.
 */
#ifndef SD_VIEW_H
#define SD_VIEW_H

#include <stddef.h>

struct session;

/* The keys, as `help view` and the `?` overlay list them. */
#define VIEW_KEYS_TEXT \
    "Tab Down j      select the next parameter (Fm omega xi eps D impacts)\n" \
    "S-Tab Up k      select the previous parameter\n" \
    "+ Right l       raise the selected parameter by its step\n" \
    "- Left h        lower it (impacts: the next or previous setting)\n" \
    "[ ]             halve or double the step of the selected parameter\n" \
    "Space           run `keep` more periods\n" \
    "r               restart from rest (x0, v0)\n" \
    "1 2 3 4         show one pane alone: phase, poincare, force, sweep\n" \
    "0               show every pane\n" \
    "Ctrl-L          redraw the screen\n" \
    "?               this list (any key closes it)\n" \
    "q Ctrl-C        back to the prompt (parameters and trajectory kept)\n"

/* Run the explorer until q or Ctrl-C.  what: NULL or "all" for every pane,
 * else the pane shown alone (phase, poincare, force, sweep).  0, or -1
 * after reporting an error (the terminal is restored either way). */
int view_run(struct session *s, const char *what);

#endif /* SD_VIEW_H */
