/* format.c - shared text output (see format.h). */
#include <config.h>
#include "format.h"

#include <string.h>

const char *const fmt_groups[] = {
    "gear", "operating", "lubricant", "model", "study", "numerics", "display", NULL
};

int
fmt_is_group(const char *name)
{
    for (int i = 0; fmt_groups[i] != NULL; i++)
        if (strcmp(fmt_groups[i], name) == 0)
            return 1;
    return 0;
}

void
fmt_param_header(FILE *out)
{
    fprintf(out, "  %-15s %-12s %-8s %-12s %s\n", "name", "value", "unit", "default",
            "meaning");
}

void
fmt_param_row(FILE *out, const sd_params *p, const param_desc *d)
{
    char val[48], def[48];
    params_format(p, d, val, sizeof val);
    params_format_default(d, def, sizeof def);
    fprintf(out, "%c %-15s %-12s %-8s %-12s %s\n", params_is_changed(p, d) ? '*' : ' ',
            d->name, val, d->unit, def, d->help);
}
