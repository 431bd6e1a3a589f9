/*
 * tableplot.h - text plots of kept tables (the --plot option of stiffness,
 * loadshare, friction, impact, meshforce): columns against a column, with
 * lines broken where x repeats or goes back (the switch instants) and at
 * absent values, a legend, labels with units, and a title with the
 * parameters.
 */
#ifndef SD_TABLEPLOT_H
#define SD_TABLEPLOT_H

struct session;
struct table;

/* Plot columns ycols[0..ny-1] of t against xcol; 0 or -1 after an error.
 * Only rows whose tag starts with tagprefix are used when it is not NULL. */
int tableplot(struct session *s, const struct table *t, const char *xcol,
              const char *const *ycols, int ny, const char *tagprefix);

#endif /* SD_TABLEPLOT_H */
