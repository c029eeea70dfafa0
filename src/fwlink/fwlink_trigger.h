/* Firmware in the loop as a sim trigger (--firmware sil|pil): every sim step the truth of
 * the step (cs_sim_truth) goes through the recovery board's sensor models (sensors.h:
 * accelerometer on A1..A3, GPS NMEA on D0, battery divider on A0, RC pulse on D2) into the
 * firmware's pins (fwlink.h); the firmware runs up to the step time and its relay (D7) and
 * servo (D9) drive the sim's actuators. The deployment reason is the firmware's own first
 * trigger (cs_fw_trigger), never the scenario's failure.
 * Sensor parameters come from the model ([sensors], uav.battery_cells, uav.battery_rint_ohm,
 * env.field_elevation_m as the home altitude MSL) and the noise is seeded from sim.seed, so a
 * run is bit-reproducible. Uses only the board interface (src/vehicle/board.h): fwlink
 * depends on vehicle, never on dynamics. */
#ifndef CS_FWLINK_TRIGGER_H
#define CS_FWLINK_TRIGGER_H
#include <stddef.h>

#include "board.h"
#include "fwlink.h"
#include "model.h"

/* Creates the trigger for firmware "sil" or "pil" (PIL: the ELF from $CHUTESIM_FW_ELF,
 * build/firmware/recovery.elf or the build tree's image). Returns 0, or 2 with a message in
 * err (unknown kind, missing ELF, bad sensor parameter). *out owns the instance: release it
 * with cs_fw_trigger_destroy. */
int cs_fw_trigger_create(const cs_model *m, const char *firmware, cs_trigger *out, char *err,
                         size_t errsz);
void cs_fw_trigger_destroy(cs_trigger *t);

/* The firmware instance behind a trigger made by cs_fw_trigger_create (NULL otherwise). */
cs_fw *cs_fw_trigger_fw(const cs_trigger *t);

/* Writes the firmware's own event log as CSV: t_s,from,to,cause (one row per entry of the
 * firmware's event ring, oldest first; times from the firmware's millisecond clock, which
 * equals simulated time). 0 ok, -1 I/O error. */
int cs_fw_trigger_write_events(const cs_trigger *t, const char *path);

/* Time (s) of the first firmware event whose cause or target state is `name` (e.g. "deploy"
 * for the servo open command, "motor_cut", "armed"); NaN if none. */
double cs_fw_trigger_event_time(const cs_trigger *t, const char *state_name);
#endif
