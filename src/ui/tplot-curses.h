/*
 * tplot-curses.h - the one owner of the curses screen, and the painter of
 * rendered text plots into it.
 *
 * tplot_curses_begin takes the terminal (first time: newterm; later: resume
 * after endwin), sets cbreak, noecho, keypad and an invisible cursor, and
 * sends stderr to a capture file so that error reports of the session
 * (sess_error) do not scribble over the screen; tplot_curses_message hands
 * them back one line at a time for a status line.  tplot_curses_end gives
 * the terminal back (cursor, endwin, stderr); it is idempotent, registered
 * with atexit on the first begin, and every exit path of a full-screen
 * command must reach it.  SIGINT keeps the session's handler (cbreak leaves
 * ISIG on): a Ctrl-C only sets sd_interrupted, which the caller polls.
 * SIGWINCH is ours while the screen is held (readline may own it at the
 * prompt), and restored at the end.  Readline never runs between begin and
 * end: the view runs inside a command.
 */
#ifndef SD_TPLOT_CURSES_H
#define SD_TPLOT_CURSES_H

#include <stddef.h>
#include "core/sd.h"

#ifdef HAVE_NCURSES
#include <curses.h>

/* Take the screen; 0, or -1 with the reason in err (no terminal, unknown
 * TERM).  On failure the terminal is left as it was. */
int tplot_curses_begin(sd_err *err);
/* Give the screen back; harmless when it is not held. */
void tplot_curses_end(void);
/* 1 between a successful begin and the matching end. */
int tplot_curses_active(void);
/* 1 once after the terminal was resized (SIGWINCH), with curses already
 * told the new size; the caller redraws everything. */
int tplot_curses_resized(void);
/* The last line written to stderr since the previous call, in buf; 1 when
 * there was one, else 0 (buf untouched). */
int tplot_curses_message(char *buf, size_t n);
/* Paint the lines of text (a tplot rendering, UTF-8) into w at (y, x),
 * clipped to h rows and wd columns (every character counts one column). */
void tplot_curses_paint(WINDOW *w, int y, int x, int h, int wd, const char *text);
#endif /* HAVE_NCURSES */

#endif /* SD_TPLOT_CURSES_H */
