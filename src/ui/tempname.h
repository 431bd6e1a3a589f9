/*
 * tempname.h - the temporary a regular file is written to before it is
 * renamed over its target (util.c's afile, gnuplot.c's figures).
 *
 * The temporary is created beside the target by mkstemp: O_CREAT|O_EXCL
 * with mode 0600, so that a file or symbolic link someone planted at the
 * name is never opened or followed (mkstemp takes another name), and
 * nobody else can read it while it is written.  Its name is the target's
 * with ".sd~" and six random characters after it, the target's name cut
 * (never the suffix) when both would exceed the directory's NAME_MAX; a
 * temporary left behind by SIGKILL is recognisable by that suffix (man
 * page, FILES).  The live temporaries are listed here so that SIGTERM and
 * SIGHUP remove them before the process ends; every error path removes
 * its own, and Ctrl-C ends the command through those paths.
 *
 * A leaf: it depends on nothing of the UI.
 */
#ifndef SD_TEMPNAME_H
#define SD_TEMPNAME_H

/* The suffix of every temporary (before its six random characters). */
#define TEMPNAME_MARK ".sd~"

/* Create the temporary of target (a path whose links are followed
 * already): *tmp (allocated) its name, *fd open for reading and writing.
 * 0, or an errno value (nothing created). */
int tempname_create(const char *target, char **tmp, int *fd);
/* The temporary tmp is gone (renamed or removed): forget it. */
void tempname_forget(const char *tmp);
/* Remove the temporary tmp and forget it. */
void tempname_remove(const char *tmp);
/* Remove the live temporaries on SIGTERM and SIGHUP, then end as the
 * signal would have (its default action, re-raised). */
void tempname_signals(void);

#endif /* SD_TEMPNAME_H */
