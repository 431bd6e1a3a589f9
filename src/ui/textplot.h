/*
 * textplot.h - print a tplot on the session's output with the session's
 * presentation choices: width from $COLUMNS or the terminal (80 when
 * neither is known), braille cells when `charset` is braille, or auto in a
 * UTF-8 locale, ASCII otherwise.  Commands fill the series and labels; this
 * decides how it looks.
 */
#ifndef SD_TEXTPLOT_H
#define SD_TEXTPLOT_H

#include "tplot.h"

struct session;

/* Set o->width and o->charset from the session (height is left alone). */
void textplot_setup(struct session *s, tplot_opts *o);
/* Render and print; 0, or -1 after reporting an error. */
int textplot_print(struct session *s, tplot_opts *o, const tplot_series *sr, size_t ns);
/* The parameters of the dimensionless point, for plot titles. */
void textplot_title_params(const struct session *s, char *buf, size_t n);

#endif /* SD_TEXTPLOT_H */
