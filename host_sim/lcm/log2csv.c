/*
 * log2csv.c - an LCM log as CSV files (see log2csv.h).
 */
#include "log2csv.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cleanup.h"
#include "lcm_conv.h"
#include "lcm_auth.h"
#include "lcmlog.h"
#include "node.h"
#include "outfile.h"
#include "adse_agent_status.h"
#include "adse_sim_ctrl.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"
#include "adse_world_state.h"

enum { F_EVENTS, F_INPUTS, F_OUTPUTS, F_WORLD, F_N };
static const char *const fname[F_N] = {"events.csv", "inputs.csv", "outputs.csv", "world.csv"};

typedef struct {
    hs_outfile_t file[F_N]; /* outfile.h: exclusive temporaries, renamed when complete */
    hs_dirlock_t lock;      /* DIR is this run's */
    FILE *f[F_N];
    int dir_slot; /* DIR in the signal cleanup when this run made it */
    adse_tick_input in;
    adse_tick_output out;
    adse_world_state ws;
    bool made_dir;
    hs_auth_t auth; /* on: every packet verified (lcm_auth.h) before it is classified */
} conv_t;

static const char *classify(const hs_lcmlog_event_t *ev, int64_t hash, int size, const char *name)
{
    const int r = hs_lcm_check(ev->data, ev->datalen, hash, size);
    return r == 0 ? name : r == HS_REJ_FINGERPRINT ? "bad-fingerprint" : "bad-size";
}

static void headers(conv_t *c)
{
    int k;
    fprintf(c->f[F_EVENTS], "event,utime_us,channel,bytes,decoded_as\n");
    fprintf(c->f[F_INPUTS], "run_id,tick,t_us,agent,u_b_x,u_b_y,u_b_z,w,has_frame,frame_t_us,n_bearings");
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) fprintf(c->f[F_INPUTS], ",b%d_id,b%d_x,b%d_y,b%d_z", k, k, k, k);
    fprintf(c->f[F_INPUTS], ",n_rx\n");
    fprintf(c->f[F_OUTPUTS], "run_id,tick,t_us,agent,status,rx_delivered,rx_rejected,msg_seq");
    hs_output_csv_header(c->f[F_OUTPUTS]);
    fprintf(c->f[F_OUTPUTS], "\n");
    fprintf(c->f[F_WORLD], "run_id,tick,t_us,msgs_sent,msgs_lost,msgs_duplicated");
    for (k = 0; k < ADSE_MAX_AGENTS; ++k) fprintf(c->f[F_WORLD], ",p_w_%d_x,p_w_%d_y,p_w_%d_z,psi_%d", k, k, k, k);
    fprintf(c->f[F_WORLD], "\n");
}

static const char *input_row(conv_t *c, const hs_lcmlog_event_t *ev)
{
    const char *what = classify(ev, __adse_tick_input_get_hash(), HS_LCM_SIZE(adse_tick_input), "adse.tick_input");
    const adse_tick_input *in = &c->in;
    int k;
    if (what[0] != 'a' || adse_tick_input_decode(ev->data, 0, (int)ev->datalen, &c->in) != (int)ev->datalen)
        return what;
    fprintf(c->f[F_INPUTS], "%lld,%lld,%lld,%d,%.17g,%.17g,%.17g,%.17g,%d,%lld,%d", (long long)in->run_id,
            (long long)in->tick, (long long)in->t_us, in->agent_id, in->u_b[0], in->u_b[1], in->u_b[2], in->w,
            in->has_frame ? 1 : 0, (long long)in->frame_t_us, in->n_bearings);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k)
        fprintf(c->f[F_INPUTS], ",%d,%.17g,%.17g,%.17g", in->bearing_id[k], in->bearing[k][0], in->bearing[k][1],
                in->bearing[k][2]);
    fprintf(c->f[F_INPUTS], ",%d\n", in->n_rx);
    return what;
}

static const char *output_row(conv_t *c, const hs_lcmlog_event_t *ev)
{
    const char *what = classify(ev, __adse_tick_output_get_hash(), HS_LCM_SIZE(adse_tick_output), "adse.tick_output");
    const adse_tick_output *out = &c->out;
    adse_agent_output_t o;
    const char *why = "";
    if (what[0] != 'a' || adse_tick_output_decode(ev->data, 0, (int)ev->datalen, &c->out) != (int)ev->datalen)
        return what;
    if (out->status < 0 || hs_output_from_lcm(out, ADSE_MAX_AGENTS, &o, &why) != 0)
        return out->status < 0 ? "adse.tick_output(refused input)" : "adse.tick_output(invalid)";
    fprintf(c->f[F_OUTPUTS], "%lld,%lld,%lld,%d,%d,%d,%d,%d", (long long)out->run_id, (long long)out->tick,
            (long long)out->t_us, out->agent_id, out->status, out->rx_delivered, out->rx_rejected, out->msg.seq);
    hs_output_csv_row(c->f[F_OUTPUTS], &o);
    fprintf(c->f[F_OUTPUTS], "\n");
    return what;
}

static const char *world_row(conv_t *c, const hs_lcmlog_event_t *ev)
{
    const char *what = classify(ev, __adse_world_state_get_hash(), HS_LCM_SIZE(adse_world_state), "adse.world_state");
    const adse_world_state *ws = &c->ws;
    int k;
    if (what[0] != 'a' || adse_world_state_decode(ev->data, 0, (int)ev->datalen, &c->ws) != (int)ev->datalen)
        return what;
    fprintf(c->f[F_WORLD], "%lld,%lld,%lld,%lld,%lld,%lld", (long long)ws->run_id, (long long)ws->tick,
            (long long)ws->t_us, (long long)ws->msgs_sent, (long long)ws->msgs_lost, (long long)ws->msgs_duplicated);
    for (k = 0; k < ADSE_MAX_AGENTS; ++k)
        fprintf(c->f[F_WORLD], ",%.17g,%.17g,%.17g,%.17g", ws->p_w[k][0], ws->p_w[k][1], ws->p_w[k][2], ws->psi[k]);
    fprintf(c->f[F_WORLD], "\n");
    return what;
}

/* s as one CSV field (RFC 4180): as is, or quoted, quotes doubled, when it holds a comma, quote, CR or LF. */
static void csv_field(FILE *f, const char *s)
{
    if (strpbrk(s, ",\"\r\n") == NULL) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s != '\0'; ++s) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* A signed log's packet (c->auth on): 0 and its payload in *pl, or the HS_REJ_* reason. */
static int open_signed(conv_t *c, const hs_lcmlog_event_t *ev, hs_lcmlog_event_t *pl)
{
    const void *d;
    size_t n;
    const int r = hs_auth_open(&c->auth, ev->channel, ev->data, ev->datalen, &d, &n, NULL);
    *pl = *ev;
    if (r != 0) return r;
    pl->data = d;
    pl->datalen = (uint32_t)n; /* n < ev->datalen */
    return 0;
}

/* What an event's (payload) bytes are: the adse type of its channel (its row written), or why not. */
static const char *classify_any(conv_t *c, const hs_lcmlog_event_t *ev)
{
    if (strcmp(ev->channel, "ADSE_CTRL") == 0)
        return classify(ev, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl), "adse.sim_ctrl");
    if (strncmp(ev->channel, "ADSE_STATUS_", 12) == 0)
        return classify(ev, __adse_agent_status_get_hash(), HS_LCM_SIZE(adse_agent_status), "adse.agent_status");
    if (strncmp(ev->channel, "ADSE_IN_", 8) == 0) return input_row(c, ev);
    if (strncmp(ev->channel, "ADSE_OUT_", 9) == 0) return output_row(c, ev);
    if (strcmp(ev->channel, "ADSE_WORLD") == 0) return world_row(c, ev);
    return "other";
}

/*
 * One event: its row in events.csv, and in the file of its type when it
 * decodes. With the key every adse packet is verified first (a rejected one
 * is listed by its reason: unsigned, bad-tag, replayed, ...); without it, a
 * signed packet is listed as such.
 */
static void convert(conv_t *c, const hs_lcmlog_event_t *raw)
{
    hs_lcmlog_event_t payload;
    const char *what;
    const bool ours = strncmp(raw->channel, "ADSE_", 5) == 0;
    if (c->auth.on && ours) {
        const int r = open_signed(c, raw, &payload);
        what = r != 0 ? hs_reject_name(r) : classify_any(c, &payload);
    } else {
        what = classify_any(c, raw);
        if (ours && strncmp(what, "bad-", 4) == 0 && adse_auth_peek(raw->data, raw->datalen, NULL, NULL, NULL))
            what = "signed";
    }
    fprintf(c->f[F_EVENTS], "%lld,%lld,", (long long)raw->eventnum, (long long)raw->timestamp);
    csv_field(c->f[F_EVENTS], raw->channel);
    fprintf(c->f[F_EVENTS], ",%lu,%s\n", (unsigned long)raw->datalen, what);
}

/* DIR (made if missing), its lock and the temporary files; 2 with the message printed. */
static int open_files(conv_t *c, const char *dir)
{
    char err[2 * HS_PATH_MAX], path[F_N][HS_PATH_MAX], tail[HS_PATH_MAX + 96];
    int k;
    /* each with room for its temporary's suffix (outfile.c makes "DIR/.NAME.<pid>.<16 hex>.tmp" in a PATH_MAX
     * buffer: before, a DIR of 4,078 characters ran with temporaries named ".events.csv." and ".world.csv.7") */
    for (k = 0; k < F_N; ++k)
        if (hs_path_join(path[k], sizeof path[k] - HS_TMP_EXTRA, dir, fname[k], HS_TMP_EXTRA, err, sizeof err) != 0)
            break;
    if (k < F_N || hs_dir_ready(dir, false, &c->made_dir, err, sizeof err) != 0) {
        const bool room = k < F_N && strlen(dir) + 1 + strlen(fname[k]) + HS_TMP_EXTRA >= HS_PATH_MAX;
        fprintf(stderr, "adse_lcmlog2csv: %s%s\n", err,
                room ? " (PATH_MAX - 1, less room for the temporary name's suffix)" : "");
        return 2;
    }
    if (c->made_dir) c->dir_slot = hs_cleanup_add(dir, true);
    if (hs_dirlock_take(&c->lock, dir, err, sizeof err) != 0) {
        fprintf(stderr, "adse_lcmlog2csv: '%s': %s\n", dir, err);
        return 2;
    }
    for (k = 0; k < F_N; ++k) {
        if (hs_outfile_open(&c->file[k], path[k], err, sizeof err) != 0) {
            fprintf(stderr, "adse_lcmlog2csv: %s\n", err);
            return 2;
        }
        c->f[k] = c->file[k].f;
    }
    snprintf(tail, sizeof tail, ": no CSV written, its temporary files in %s removed", dir);
    hs_cleanup_message("adse_lcmlog2csv: interrupted by ", tail);
    return 0;
}

/* Close the files and rename them into place (rc 0), or remove them (and the folder, if this run made it). */
static int close_files(conv_t *c, const char *dir, int rc)
{
    hs_outfile_t *const o[F_N] = {&c->file[0], &c->file[1], &c->file[2], &c->file[3]};
    char err[2 * HS_PATH_MAX];
    int k;
    if (rc == 0 && hs_outfiles_commit(o, F_N, err, sizeof err) != 0) {
        fprintf(stderr, "adse_lcmlog2csv: writing the CSV files in %s failed: %s\n", dir, err);
        rc = 1;
    }
    for (k = 0; k < F_N; ++k) hs_outfile_discard(o[k]);
    hs_dirlock_release(&c->lock);
    if (rc != 0 && c->made_dir) (void)rmdir(dir);
    hs_cleanup_drop(c->dir_slot);
    return rc;
}

/* Every event of the log after ev (already read) into the files: 0, or 2 on a corrupt log (message printed). */
static int convert_all(conv_t *c, hs_lcmlog_reader_t *log, hs_lcmlog_event_t *ev)
{
    char err[HS_LCMLOG_ERR];
    int got = 1;
    headers(c);
    for (; got == 1; got = hs_lcmlog_next(log, ev, err, sizeof err)) convert(c, ev);
    if (got == 0) return 0;
    fprintf(stderr, "adse_lcmlog2csv: %s\n", err);
    return 2;
}

/* Does the log's first event fit the key (signed with one, plain without)? 0, or 2 with the message. */
static int signing_fits(const hs_lcmlog_event_t *ev, const char *log_path, const uint8_t *key)
{
    const bool env = strncmp(ev->channel, "ADSE_", 5) == 0 && adse_auth_peek(ev->data, ev->datalen, NULL, NULL, NULL) &&
                     hs_lcm_check(ev->data, ev->datalen, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl)) != 0;
    if (env && key == NULL) {
        fprintf(stderr, "adse_lcmlog2csv: %s: its packets are signed (lcm_auth.h): give the run's --key-file\n",
                log_path);
        return 2;
    }
    if (!env && key != NULL) {
        fprintf(stderr, "adse_lcmlog2csv: %s: its first packet (%s) is not signed: --key-file is for a signed log\n",
                log_path, ev->channel);
        return 2;
    }
    return 0;
}

int hs_log2csv(const char *log_path, const char *dir, bool unverified, const uint8_t *key)
{
    conv_t *c = calloc(1, sizeof *c);
    hs_lcmlog_reader_t log;
    hs_lcmlog_event_t ev;
    char err[HS_LCMLOG_ERR];
    int rc = 2;
    int k;
    if (c == NULL) {
        fprintf(stderr, "adse_lcmlog2csv: out of memory\n");
        return 1;
    }
    for (k = 0; k < F_N; ++k) c->file[k].slot = -1;
    hs_auth_init_offline(&c->auth, key, 0xFFFFu); /* every sender: the world and each agent (lcm_auth.h) */
    c->lock.fd = c->lock.slot = c->dir_slot = -1;
    /* the first event is read before anything is created: a file that is no log writes nothing */
    if (hs_lcmlog_open(&log, log_path, !unverified, err, sizeof err) != 0) {
        fprintf(stderr, "adse_lcmlog2csv: %s\n", err);
        free(c);
        return 2;
    }
    switch (hs_lcmlog_next(&log, &ev, err, sizeof err)) {
    case 1:
        rc = signing_fits(&ev, log_path, key);
        if (rc == 0) rc = open_files(c, dir);
        break;
    case 0: fprintf(stderr, "adse_lcmlog2csv: %s: no events in it\n", log_path); break;
    default: fprintf(stderr, "adse_lcmlog2csv: %s\n", err); break;
    }
    if (rc == 0) rc = convert_all(c, &log, &ev);
    if (rc == 0 && !log.verified)
        fprintf(stderr, "adse_lcmlog2csv: %s: no integrity record (%s): not verified\n", log_path,
                HS_LCMLOG_DIGEST_CHANNEL);
    hs_lcmlog_close(&log);
    rc = close_files(c, dir, rc);
    free(c);
    return rc;
}
