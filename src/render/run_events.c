/* Event times of a recorded run for the HUD and the settling canopy: RUN_DIR/events.csv
 * (t_s,event,detail), with fallbacks on the trajectory's phase column. */
#include "render_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set_first(double *slot, double t)
{
    if (isnan(*slot)) *slot = t;
}

void cs_run_events_load(cs_run_events *ev, const cs_run_data *rd)
{
    ev->failure = ev->detection = ev->door_open = NAN;
    ev->line_stretch = ev->full_inflation = ev->touchdown = NAN;
    char path[1200];
    snprintf(path, sizeof path, "%s/events.csv", rd->dir);
    FILE *f = fopen(path, "r");
    if (f) {
        char line[1024];
        while (fgets(line, sizeof line, f)) {
            char *end;
            double t = strtod(line, &end);
            if (end == line || *end != ',' || !isfinite(t)) continue; /* header, junk */
            char *name = end + 1;
            size_t k = strcspn(name, ",\r\n");
            name[k] = '\0';
            if (!strcmp(name, "failure"))
                set_first(&ev->failure, t);
            else if (!strcmp(name, "detection"))
                set_first(&ev->detection, t);
            else if (!strcmp(name, "door_open"))
                set_first(&ev->door_open, t);
            else if (!strcmp(name, "line_stretch"))
                set_first(&ev->line_stretch, t);
            else if (!strcmp(name, "full_inflation"))
                set_first(&ev->full_inflation, t);
            else if (!strcmp(name, "touchdown"))
                set_first(&ev->touchdown, t);
        }
        fclose(f);
    }
    if (!rd->has_phase) return;
    /* Without the event log: the pack leaving (first row past cruise/failure) is the
     * latest the trigger can have fired; touchdown is the first landed row. */
    for (int i = 0; i < rd->nrows; i++) {
        const char *ph = rd->phase[i];
        double t = rd->v[(size_t)i * CS_C_COUNT + CS_C_T];
        if (isnan(ev->detection) && isnan(ev->door_open) && ph[0] && strcmp(ph, "cruise") &&
            strcmp(ph, "failure"))
            ev->detection = t;
        if (isnan(ev->failure) && !strcmp(ph, "failure")) ev->failure = t;
        if (isnan(ev->touchdown) && !strcmp(ph, "landed")) ev->touchdown = t;
    }
    if (isnan(ev->detection) && !isnan(ev->door_open)) ev->detection = ev->door_open;
}
