/*
 * replay_run.c - the replay run of the boards that run under QEMU
 * (replay_run.h): a recorded input stream through the firmware loop,
 * SysTick-paced at 2 ms, the output stream written back (adse_replay.h),
 * both host files through semihosting.
 *
 *   qemu-system-arm -M <machine> -nographic \
 *       -semihosting-config enable=on,target=native -kernel adse.elf \
 *       [-icount shift=0] -append "IN.adri OUT.adro [AUTH]"
 * (without -append: replay_in.adri / replay_out.adro in QEMU's cwd). AUTH:
 * "signed" or "signed:KIND:FROM:N", the replay HAL's signing option
 * (replay_hal.h, adse_replay_hal_auth); none = unsigned.
 *
 * Measures, per tick, the SysTick counts spent inside adse_loop_tick. SysTick
 * runs from the processor clock (CLKSOURCE=1), which QEMU derives from its
 * virtual clock at the board's nominal rate (mps2-an386: 25 MHz; netduinoplus2:
 * 168 MHz). Under -icount shift=0 the virtual clock advances exactly 1 ns per
 * executed instruction, so one SysTick count = 1e9 / systick_hz instructions
 * (40 and 5.95); a calibration loop of known length at boot checks that factor
 * (printed with the value expected). Without -icount the figures are host-time
 * noise.
 *
 * Stack: the unused stack is painted at boot; after the run the lowest
 * overwritten word gives the measured high-water mark below the tick's entry.
 *
 * Exit status: 0 done, 1 I/O or format error, 2 loop init refused.
 */
#include <stdint.h>
#include <string.h>
#include "adse_auth.h"
#include "adse_hal.h"
#include "adse_msg_lcm.h"
#include "adse_replay.h"
#include "cm4.h"
#include "loop.h"
#include "replay_hal.h"
#include "replay_run.h"
#include "semihost.h"

#define TICK_HZ 500u
#define CAL_INSN 400000u
#define PAINT 0xA5A5A5A5u

extern uint32_t __stack_bottom[];

static volatile uint32_t systicks;
static uint32_t reload; /* SysTick counts per 2 ms tick, minus 1 */
static uint32_t hz;     /* SysTick counts per second */
static uint8_t inbuf[ADSE_REPLAY_IN_REC_SIZE];
static uint8_t outbuf[ADSE_REPLAY_OUT_REC_SIZE];
static adse_replay_in_t rec;
static adse_replay_out_t orec;
static char cmdline[256];

void SysTick_Handler(void) { systicks++; }

/* SysTick counts -> instructions (1 ns of virtual time each under -icount shift=0), rounded. */
static uint64_t insn_of(uint64_t counts) { return (counts * 1000000000u + hz / 2u) / hz; }

/*
 * (interrupt count, counter) read consistently. QEMU reads CVR = 0 at the
 * instant of the reload whose interrupt is already counted: that is the start
 * of the new period, i.e. RELOAD + 1 counts before the next 0.
 */
static void snapshot(uint32_t *t, uint32_t *c)
{
    do {
        *t = systicks;
        *c = SYST_CVR;
    } while (*t != systicks);
    if (*c == 0u) *c = reload + 1u;
}

/* Elapsed SysTick counts since (t0, c0), wrap-safe across reloads. */
static uint32_t counts_since(uint32_t t0, uint32_t c0)
{
    uint32_t t1, c1;
    snapshot(&t1, &c1);
    return (t1 - t0) * (reload + 1u) + c0 - c1;
}

/* Exactly 2 * n + small-constant instructions. */
static void __attribute__((noinline)) spin(uint32_t n)
{
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

static void paint_stack(void)
{
    volatile uint32_t here;
    uint32_t *p = __stack_bottom;
    uint32_t *lim = (uint32_t *)((uintptr_t)&here - 256u);
    while (p < lim) *p++ = PAINT;
}

static uintptr_t stack_low_water(void)
{
    const uint32_t *p = __stack_bottom;
    while (*p == PAINT) ++p;
    return (uintptr_t)p;
}

/* "k v\n" on the console; integers by hand (newlib's printf would pull in stdio and its allocator). */
static void say(const char *k, uint64_t v)
{
    char b[24];
    int n = 23;
    b[n] = '\0';
    do {
        b[--n] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && n > 0);
    board_console_puts(k);
    board_console_puts(&b[n]);
    board_console_puts("\n");
}

/*
 * The cost of message authentication (codec/auth) as the loop pays it:
 * instructions per sign (in place: the payload already at frame +
 * ADSE_AUTH_HDR_SIZE, as the loop encodes it) and per verify of one payload of
 * len bytes with the loop's associated data, the mean of AUTH_REPS calls
 * (SysTick resolution 40 instructions / AUTH_REPS). The verifier's window is
 * reset before each verify (a few instructions, counted).
 */
#define AUTH_REPS 64u
static void auth_cost(size_t len, const char *sign_name, const char *verify_name)
{
    static uint8_t frame[ADSE_MSG_WIRE_SIZE + ADSE_AUTH_OVERHEAD];
    static adse_auth_signer_t sg;
    static adse_auth_verifier_t v;
    static const char ad[] = ADSE_LOOP_RADIO_AD;
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    uint32_t t0, c0, k, n_ok = 0, c_sign, c_verify;
    size_t flen = 0;
    for (k = 0; k < ADSE_AUTH_KEY_SIZE; ++k) key[k] = (uint8_t)k; /* the replay HAL's test key */
    for (k = 0; k < len; ++k) frame[ADSE_AUTH_HDR_SIZE + k] = (uint8_t)(k * 7u);
    (void)adse_auth_signer_init(&sg, key, 0, 1, 0);
    (void)adse_auth_verifier_init(&v, key, 0, 0x2u, 0);
    __asm volatile("wfi");
    snapshot(&t0, &c0);
    for (k = 0; k < AUTH_REPS; ++k)
        (void)adse_auth_sign(&sg, ad, sizeof ad - 1u, frame + ADSE_AUTH_HDR_SIZE, len, frame, sizeof frame, &flen);
    c_sign = counts_since(t0, c0);
    __asm volatile("wfi");
    snapshot(&t0, &c0);
    for (k = 0; k < AUTH_REPS; ++k) {
        v.win[1].top = 0;
        v.win[1].bitmap = 0;
        n_ok += adse_auth_verify(&v, ad, sizeof ad - 1u, frame, flen, NULL, NULL, NULL) == ADSE_AUTH_OK ? 1u : 0u;
    }
    c_verify = counts_since(t0, c0);
    say(sign_name, (insn_of(c_sign) + AUTH_REPS / 2u) / AUTH_REPS);
    say(verify_name, n_ok == AUTH_REPS ? (insn_of(c_verify) + AUTH_REPS / 2u) / AUTH_REPS : 0u);
}

/* The signing figures of the run (the signed-replay test reads them). */
static void auth_report(const adse_loop_counters_t *k)
{
    const adse_replay_auth_stats_t *a = adse_replay_hal_auth_stats();
    say("adse-fw: signing ", adse_loop_signing() ? 1u : 0u);
    say("adse-fw: rx_unsigned ", k->n_rx_unsigned);
    say("adse-fw: rx_bad_tag ", k->n_rx_bad_tag);
    say("adse-fw: rx_replayed ", k->n_rx_replayed);
    say("adse-fw: rx_unknown ", k->n_rx_unknown);
    say("adse-fw: tx_verified ", a->n_tx_ok);
    say("adse-fw: tx_bad ", a->n_tx_bad);
    say("adse-fw: tx_digest ", a->tx_digest);
}

/* Split the command line into at most max words (QEMU passes "KERNEL ARGS..."). */
static int words(char *s, char **w, int max)
{
    int n = 0;
    while (*s != '\0' && n < max) {
        while (*s == ' ') *s++ = '\0';
        if (*s == '\0') break;
        w[n++] = s;
        while (*s != '\0' && *s != ' ') ++s;
    }
    return n;
}

/* Per-tick instruction statistics of the run. */
static struct {
    uint32_t n, cal, cmin, cmax, imax;
    uint64_t csum;
    uintptr_t sp_entry;
    int64_t tick_us; /* the stream's nominal tick (its parameters) */
} R = {0, 0, UINT32_MAX, 0, 0, 0, 0, 0};

/* Exit through semihosting with status after "adse-fw: what name\n" (name may be NULL). */
static void __attribute__((noreturn)) die(int status, const char *what, const char *name)
{
    board_console_puts("adse-fw: ");
    board_console_puts(what);
    if (name != NULL) board_console_puts(name);
    board_console_puts("\n");
    sh_exit(status);
}

/* The command line, the input header, adse_loop_init and the output header; exits on any error. */
static void start(int *fi, int *fo)
{
    uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE];
    uint8_t ohdr[ADSE_REPLAY_OUT_HDR_SIZE];
    static adse_params_t prm; /* static: the stm32f405 image has a 4 KiB stack */
    static adse_agent_config_t cfg;
    const char *in_path = "replay_in.adri", *out_path = "replay_out.adro";
    const char *auth = NULL;
    char *w[4];
    int nw, a0;
    adse_status_t s;

    if (sh_cmdline(cmdline, sizeof cmdline) == 0) {
        nw = words(cmdline, w, 4);
        a0 = nw > 0 && strstr(w[0], ".elf") != NULL ? 1 : 0; /* the kernel's name first, or not */
        if (nw - a0 >= 2) {
            in_path = w[a0];
            out_path = w[a0 + 1];
        }
        if (nw - a0 >= 3) auth = w[a0 + 2];
    }
    if (adse_replay_hal_auth(auth) != 0) die(1, "unknown signing option (replay_hal.h): ", auth);
    *fi = sh_open(in_path, SH_MODE_RB);
    if (*fi < 0 || sh_read(*fi, hdr, sizeof hdr) != 0u) die(1, "cannot read replay header from ", in_path);
    if (adse_replay_get_in_header(&prm, &cfg, hdr) != ADSE_REPLAY_OK) {
        say("adse-fw: the file says version ", adse_replay_version(hdr));
        say("adse-fw: this build reads version ", ADSE_REPLAY_VERSION);
        die(1, "not a replay input stream of this build's version (magic, sizes or LCM type differ): ", in_path);
    }
    s = adse_loop_init(&prm, &cfg);
    if (s == ADSE_E_PARAM) {
        adse_param_id_t id;
        if (adse_params_check_field(&prm, &id) != ADSE_OK)
            die(2, "adse_loop_init: ADSE_E_PARAM: the stream's parameter out of its range: ", adse_param_desc(id)->key);
    }
    if (s != ADSE_OK) die(2, "adse_loop_init: ", adse_status_str(s));
    R.tick_us = prm.tick_us;
    *fo = sh_open(out_path, SH_MODE_WB);
    adse_replay_put_out_header(ohdr, cfg.id, cfg.n_nbrs);
    if (*fo < 0 || sh_write(*fo, ohdr, sizeof ohdr) != 0u) die(1, "cannot write ", out_path);
}

/* The figures of the run on the console (firmware/README.md; make firmware-report reads them). */
static void report(void)
{
    const adse_loop_counters_t *k = adse_loop_counters();
    say("adse-fw: ticks ", R.n);
    say("adse-fw: steps_ok ", k->n_steps_ok);
    say("adse-fw: steps_warn ", k->n_steps_warn);
    say("adse-fw: steps_rejected ", k->n_steps_rejected);
    say("adse-fw: rx_frames ", k->n_rx);
    say("adse-fw: rx_dropped ", k->n_rx_size + k->n_rx_decode + k->n_rx_invalid + k->n_rx_superseded);
    say("adse-fw: tx_frames ", adse_replay_hal_n_sent());
    say("adse-fw: tx_bytes ", adse_replay_hal_tx_bytes());
    say("adse-fw: tx_max ", adse_replay_hal_tx_max());
    say("adse-fw: tick_us ", (uint64_t)R.tick_us);
    auth_report(k);
    /* The spin is CAL_INSN (+ ~10) instructions: expected CAL_INSN * hz / 1e9 counts. */
    say("adse-fw: systick_hz ", hz);
    say("adse-fw: calib_counts_per_400000_insn ", R.cal);
    say("adse-fw: calib_expected ", ((uint64_t)CAL_INSN * hz + 500000000u) / 1000000000u);
    say("adse-fw: insn_per_1000_systick_counts ", insn_of(1000u));
    if (R.n > 0u) {
        say("adse-fw: tick_insn_max ", insn_of(R.cmax));
        say("adse-fw: tick_insn_max_at ", R.imax);
        say("adse-fw: tick_insn_mean ", insn_of(R.csum) / R.n);
        say("adse-fw: tick_insn_min ", insn_of(R.cmin));
    }
    say("adse-fw: stack_hwm_below_tick_entry_bytes ", (uint64_t)(R.sp_entry - stack_low_water()));
}

void adse_replay_run(uint32_t systick_hz)
{
    int fi, fo;
    uint32_t t0, c0;

    hz = systick_hz;
    reload = systick_hz / TICK_HZ - 1u;
    SYST_RVR = reload;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;

    /* Calibration: CAL_INSN instructions of spin at tick start. */
    __asm volatile("wfi");
    snapshot(&t0, &c0);
    spin(CAL_INSN / 2u);
    R.cal = counts_since(t0, c0);

    start(&fi, &fo);
    paint_stack();
    {
        volatile uint32_t marker;
        R.sp_entry = (uintptr_t)&marker;
    }
    for (;;) {
        const size_t left = sh_read(fi, inbuf, sizeof inbuf);
        uint32_t c;
        if (left == sizeof inbuf) break; /* end of stream */
        if (left != 0u || adse_replay_get_in(&rec, inbuf, R.n) != ADSE_REPLAY_OK) die(1, "bad or partial record", NULL);
        adse_replay_hal_feed(&rec);
        __asm volatile("wfi"); /* the 2 ms tick */
        snapshot(&t0, &c0);
        (void)adse_loop_tick();
        c = counts_since(t0, c0);
        R.csum += c;
        if (c < R.cmin) R.cmin = c;
        if (c > R.cmax) {
            R.cmax = c;
            R.imax = R.n;
        }
        adse_replay_out_fill(&orec, R.n);
        adse_replay_put_out(outbuf, &orec);
        if (sh_write(fo, outbuf, sizeof outbuf) != 0u) die(1, "write failed", NULL);
        R.n++;
    }
    (void)sh_close(fi);
    (void)sh_close(fo);
    say("adse-fw: auth_msg_bytes ", (uint64_t)ADSE_MSG_WIRE_SIZE);
    auth_cost(ADSE_MSG_WIRE_SIZE, "adse-fw: auth_sign_insn_msg ", "adse-fw: auth_verify_insn_msg ");
    auth_cost(64u, "adse-fw: auth_sign_insn_64 ", "adse-fw: auth_verify_insn_64 ");
    report();
    sh_exit(0);
}
