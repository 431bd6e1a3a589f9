/*
 * gnuplot.h - drive gnuplot: commands and inline data into one gnuplot
 * process through a pipe, or the very same text into a self-contained
 * script file.
 *
 * A handle (struct gp, opaque) is opened for a target (struct gp_target):
 * an output file whose extension picks the terminal (.png pngcairo, .svg
 * svg, .pdf pdfcairo), or the screen (the default terminal, gnuplot run
 * with -persist), or, for scripts only, no terminal at all.  The caller
 * writes comments, gp_output() (the terminal and output lines), data
 * blocks and plot commands, then gp_close().  Data always travels inline
 * as data blocks ($name << EOD ... EOD); nothing is written to temporary
 * data files.
 *
 * Sizes are in device units: pixels for png and svg, PostScript points
 * (1/72 inch) for pdf.  Every text is enhanced text (sub- and superscripts,
 * Greek letters as UTF-8); gp_text escapes names that must show as they are.
 *
 * Figures are atomic.  gnuplot writes, as its /dev/fd/3, into a file we
 * opened: for a regular FILE its temporary beside it (tempname.h), for a
 * device or FIFO an unlinked file.  gp_close renames the temporary over
 * FILE (or copies the figure into the device, every write checked) only
 * when gnuplot exited with status 0, warned of no broken figure and the
 * file ends as its format does, and otherwise removes it and reports why
 * with what gnuplot printed (its stdout and stderr go to an unlinked
 * temporary file, never to the terminal).  An existing FILE is therefore
 * never lost.  A write to a gnuplot that has exited fails with
 * EPIPE (SIGPIPE is ignored by the UI) and is reported as "gnuplot exited".
 *
 * The program is $GNUPLOT when set and not empty, else GNUPLOT_DEFAULT
 * (found by configure); it is one program name or path, not a shell
 * command.  gnuplot runs in a process group of its own, so Ctrl-C at the
 * terminal does not close persistent plot windows; while spurdyn waits for
 * it, Ctrl-C terminates it instead.
 *
 * Ownership: a handle owns its stream, process and temporary files;
 * gp_close and gp_abort free it (NULL is a no-op for gp_abort).  The
 * target's path must outlive the handle.
 */
#ifndef SD_GNUPLOT_H
#define SD_GNUPLOT_H

#include <stddef.h>
#include <stdio.h>

/* Where a figure goes. */
enum gp_term {
    GP_TERM_NONE,             /* scripts only: no terminal set (the user picks one) */
    GP_TERM_SCREEN,           /* gnuplot's default terminal, -persist */
    GP_TERM_PNG,              /* pngcairo */
    GP_TERM_SVG,              /* svg */
    GP_TERM_PDF               /* pdfcairo */
};

/* Default and allowed figure sizes, device units (pixels or points). */
#define GP_PIXELS_W 800
#define GP_PIXELS_H 600
#define GP_POINTS_W 504       /* 7 x 5 inches */
#define GP_POINTS_H 360
#define GP_SIZE_MIN 100
#define GP_SIZE_MAX 10000

/* The house style (`set figure_style`): paper sizes text and lines for a
 * figure printed one journal column (85 mm) wide, whatever its size in
 * pixels; screen uses a fixed readable size for a window or a web page. */
enum gp_figstyle { GP_STYLE_PAPER, GP_STYLE_SCREEN };

#define GP_FONT_DEFAULT "DejaVu Sans"   /* has the Greek letters and the combining marks */
#define GP_FONT_NAME_MAX 64

struct gp_target {
    const char *path;         /* figure file (not owned), NULL for SCREEN and NONE */
    int term;                 /* enum gp_term */
    double width, height;     /* pixels (png, svg) or points (pdf); 0 for SCREEN, NONE */
    int style;                /* enum gp_figstyle */
    char font[GP_FONT_NAME_MAX]; /* font family ("" : GP_FONT_DEFAULT) */
    double font_size;         /* points (0: from the style and the width) */
};

/* Fill t for path (NULL: the screen) and an optional "WxH" size (NULL: the
 * default).  Returns 0, or -1 with a message: unknown extension, bad size,
 * or a size without a file. */
int gp_target_init(struct gp_target *t, const char *path, const char *size, char *msg,
                   size_t n);

/* The style of t, and an optional --font "NAME", "NAME,SIZE" or ",SIZE"
 * (SIZE in points, 4 to 100; NULL: the style's).  0, or -1 with a message. */
int gp_target_style(struct gp_target *t, int style, const char *font, char *msg, size_t n);

/* The text size of t in the terminal's points, and the factor applied to
 * every line width (the terminal's linewidth). */
double gp_font_points(const struct gp_target *t);
double gp_line_scale(const struct gp_target *t);
/* How much wider (*hs) and taller (*vs) than the cairo terminals' the
 * target's terminal lays out text: 1 and 1 but for svg (gnuplot.c says
 * why).  Layouts measured on pngcairo multiply their character widths and
 * line heights by these. */
void gp_text_scale(const struct gp_target *t, double *hs, double *vs);

/* The gnuplot program ($GNUPLOT or GNUPLOT_DEFAULT). */
const char *gp_program(void);

/* Nonzero when a window can be opened (DISPLAY is set and not empty). */
int gp_have_display(void);

struct gp;

/* Start gnuplot for a file or SCREEN target.  On failure (no gnuplot, the
 * figure's directory not writable) NULL and a message; nothing is left on
 * disk. */
struct gp *gp_open_pipe(const struct gp_target *t, char *msg, size_t n);

/* Write a script to path (atomically: temporary file, renamed by
 * gp_close), or to the caller's stream out (not closed).  A file target
 * makes the script set that terminal and output; GP_TERM_NONE leaves the
 * terminal to whoever runs it. */
struct gp *gp_open_script(const char *path, const struct gp_target *t, char *msg, size_t n);
struct gp *gp_open_stream(FILE *out, const struct gp_target *t);

/* Writing.  After a write error (gnuplot gone) these do nothing more; the
 * error is reported by gp_close. */
FILE *gp_file(struct gp *g);  /* the stream, for helpers that take a FILE * */
void gp_printf(struct gp *g, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Write s as a double-quoted gnuplot string ("\\" and "\"" escaped, a
 * newline as \n, other control characters dropped). */
void gp_quote(struct gp *g, const char *s);
/* Write s as a double-quoted string of enhanced text that shows s as it
 * is: the markup characters ^ _ @ & ~ { } are escaped.  For names that
 * come from tables (column names, tags, titles); labels written as markup
 * go through gp_quote. */
void gp_text(struct gp *g, const char *s);
/* The terminal and output lines of the target (once, before any plot),
 * followed by the house style: enhanced text (UTF-8), the font and line
 * widths of the style, a colour-blind-safe palette (Okabe and Ito) as the
 * line types, light dotted grid, ticks outward on the left and bottom only,
 * the key inside the frame without a box. */
void gp_output(struct gp *g);

/* Data blocks: "$name << EOD", rows of numbers (%.10g; NaN and infinities
 * as NaN, which gnuplot leaves out and which breaks a line), an empty line
 * where a line must break, and "EOD". */
void gp_data_begin(struct gp *g, const char *name);
void gp_data_row(struct gp *g, const double *v, size_t n);
void gp_data_break(struct gp *g);
void gp_data_end(struct gp *g);

/* Finish: close the output, let gnuplot exit, check its status and the
 * figure, rename it into place (scripts: commit the file).  Returns 0 with
 * msg holding gnuplot's warnings ("" when none), or -1 with the reason. */
int gp_close(struct gp *g, char *msg, size_t n);

/* Give up: stop gnuplot, remove temporary files, keep any old figure. */
void gp_abort(struct gp *g);

#endif /* SD_GNUPLOT_H */
