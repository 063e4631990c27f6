/*
 * log2csv.h - an LCM log of an adse run as CSV files (adse_lcmlog2csv; its
 * command line is cli/lcmlog2csv_main.c).
 *
 * DIR/events.csv   every event: index, receive time, channel, bytes, what it is
 *                  (the adse type, or why it is not one: size, fingerprint)
 * DIR/inputs.csv   ADSE_IN_<i>: tick, agent, sensor input (bearings), messages carried
 * DIR/outputs.csv  ADSE_OUT_<i>: tick, agent, status, message counts, command and the
 *                  whole telemetry (columns from lcm/lcm_conv.c)
 * DIR/world.csv    ADSE_WORLD: tick, true positions and yaws, link counters
 * Packets that do not decode are listed in events.csv only; a channel name
 * with a comma, quote or line break is quoted (RFC 4180). The log is read by
 * lcmlog.h's bounded reader: a corrupt or cut log, or one without its
 * integrity record (unless unverified), is an error (exit 2) and writes
 * nothing. DIR is locked for the conversion and the files are written to
 * exclusive temporaries, renamed when complete (cli/outfile.h); on an error
 * or SIGINT / SIGTERM they are removed, and DIR too if this run made it.
 */
#ifndef HS_LOG2CSV_H
#define HS_LOG2CSV_H

#include <stdbool.h>
#include <stdint.h>

/*
 * Returns the exit code: 0 ok, 1 writing failed, 2 bad input (log unreadable
 * or corrupt, folder not creatable). unverified: accept a log that has no
 * integrity record (one of lcm-logger); a record that is there is checked.
 * key (16 bytes, lcm_auth.h): the log of a signed run; every adse packet is
 * verified before it is decoded, a rejected one is listed in events.csv by
 * its reason (bad-tag, replayed, unknown-key, ...) and goes in no other file.
 * A signed log without the key, or an unsigned one with it, is refused (2).
 */
int hs_log2csv(const char *log_path, const char *dir, bool unverified, const uint8_t *key);

#endif /* HS_LOG2CSV_H */
