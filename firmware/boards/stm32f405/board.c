/*
 * board.c - STM32F405 (1 MiB flash, 128 KiB SRAM + 64 KiB CCM) port skeleton.
 *
 * Links the real loop and lib for the real chip; it is not run here. Every
 * function marked PORTING POINT is a stub to replace with the flight
 * controller's drivers (see firmware/README.md). As shipped, the state read
 * reports "no estimate", so the loop commands hover every tick and never
 * steps the agent: safe on a bench.
 *
 * Clock: clock.c brings the chip to 168 MHz from the HSE crystal (or leaves
 * it on the 16 MHz HSI if the crystal or the PLL fails; the tick stays 2 ms
 * either way, SysTick is programmed from the clock actually running).
 * replay_main.c is the same board running recorded inputs (the image that
 * `make test` boots under QEMU's netduinoplus2).
 */
#include <stdint.h>
#include <string.h>
#include "adse_hal.h"
#include "cm4.h"
#include "loop.h"
#include "stm32f405.h"

#define TICK_HZ 500u

static uint32_t core_mhz = STM32_HSI_HZ / 1000000u; /* set in main from the clock tree */
static uint32_t reload = STM32_HSI_HZ / TICK_HZ - 1u;
static volatile uint32_t systicks;
static volatile uint32_t tick_pending;

void SysTick_Handler(void)
{
    systicks++;
    tick_pending = 1u;
}

int64_t adse_hal_time_us(void)
{
    uint32_t t, c;
    do {
        t = systicks;
        c = SYST_CVR;
    } while (t != systicks);
    return (int64_t)t * (int64_t)(1000000u / TICK_HZ) + (int64_t)((reload - c) / core_mhz);
}

/* PORTING POINT: copy the autopilot's latest attitude/velocity estimate. */
bool adse_hal_state_read(adse_hal_state_t *out)
{
    (void)out;
    return false;
}

/* PORTING POINT: hand over the newest frame from the vision pipeline (ISR/DMA double buffer). */
bool adse_hal_camera_poll(adse_hal_frame_t *out, uint32_t *n_dropped)
{
    (void)out;
    (void)n_dropped;
    return false;
}

/* PORTING POINT: pop one frame from the radio driver's receive ring. */
int adse_hal_radio_recv(uint8_t *buf, size_t cap)
{
    (void)buf;
    (void)cap;
    return 0;
}

/* PORTING POINT: copy into the radio driver's transmit ring. */
int adse_hal_radio_send(const uint8_t *buf, size_t len)
{
    (void)buf;
    (void)len;
    return 0;
}

/*
 * The team key from OTP block 0 (the STM32F405's one-time-programmable area,
 * 0x1FFF7800, 32 bytes per block; written once at provisioning, e.g. with
 * STM32CubeProgrammer, and lockable through its lock byte). An unwritten
 * block reads all 0xFF: no key. PORTING POINT: a board with a secure element
 * reads it there instead.
 */
#define OTP_BLOCK0 ((const volatile uint8_t *)0x1FFF7800u)
bool adse_hal_team_key(uint8_t key[ADSE_AUTH_KEY_SIZE])
{
    uint8_t k, all = 0xFFu;
    for (k = 0; k < ADSE_AUTH_KEY_SIZE; ++k) all &= OTP_BLOCK0[k];
    if (all == 0xFFu) return false;
    for (k = 0; k < ADSE_AUTH_KEY_SIZE; ++k) key[k] = OTP_BLOCK0[k];
    return true;
}

/*
 * The boot session (adse_hal.h): flash sector 4 (64 KiB at 0x08010000, kept
 * out of the image by link.ld) is a unary counter, one byte per boot: at the
 * first call the first erased (0xFF) byte is programmed to 0x00 and read back
 * (write, then use), and the session is the number of programmed bytes, this
 * boot's included. 65,536 bytes = sessions 1 .. 65,535 plus one spare, which
 * matches ADSE_HAL_SESSION_MAX. Erasing the sector is only allowed
 * together with a new team key (a repeated session under one key would make
 * the neighbours take this board's frames as replays). A full sector, a
 * programming error or a byte that does not read back: no session (the loop
 * then refuses to start with a key). Runs once at boot, before the tick
 * starts: programming one byte stalls the flash for ~16 us.
 */
#define SESSION_BASE ((volatile uint8_t *)0x08010000u)
#define SESSION_BYTES 65536u
static uint32_t boot_session;

static bool flash_program_byte(volatile uint8_t *p)
{
    bool ok;
    if ((FLASH_CR & FLASH_CR_LOCK) != 0u) {
        FLASH_KEYR = FLASH_KEY1;
        FLASH_KEYR = FLASH_KEY2;
    }
    FLASH_SR = FLASH_SR_ERRORS; /* clear stale error flags (write 1 to clear) */
    FLASH_CR = FLASH_CR_PG;     /* PSIZE = x8 */
    *p = 0x00u;
    while ((FLASH_SR & FLASH_SR_BSY) != 0u) {}
    ok = (FLASH_SR & FLASH_SR_ERRORS) == 0u && *p == 0x00u;
    FLASH_CR = FLASH_CR_LOCK;
    return ok;
}

bool adse_hal_boot_session(uint32_t *session)
{
    uint32_t k = 0;
    if (boot_session == 0u) {
        while (k < SESSION_BYTES && SESSION_BASE[k] == 0x00u) ++k;
        if (k >= SESSION_BYTES - 1u || SESSION_BASE[k] != 0xFFu || !flash_program_byte(&SESSION_BASE[k])) return false;
        boot_session = k + 1u;
    }
    *session = boot_session;
    return true;
}

/* PORTING POINT: forward to the low-level velocity/yaw-rate controller. */
void adse_hal_setpoint(const float u_y[3], float yaw_rate_rad_s)
{
    (void)u_y;
    (void)yaw_rate_rad_s;
}

/*
 * PORTING POINT: this agent's configuration (id, neighbours, initial
 * estimate) - from a parameter store or a build-time table per vehicle.
 */
static void agent_config(adse_agent_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->id = 0;
    cfg->n_nbrs = 1;
    cfg->nbr[0].id = 1;
    cfg->nbr[0].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    cfg->pose0.p = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
    cfg->seed = 1u;
}

int main(void)
{
    static adse_params_t prm; /* static: keep main's stack small */
    static adse_agent_config_t cfg;
    const stm32_clock_t clk = stm32_clock_init(); /* PORTING POINT: refuse to arm if clk.failed */
    core_mhz = clk.sysclk_hz / 1000000u;
    reload = clk.sysclk_hz / TICK_HZ - 1u;
    adse_params_default(&prm);
    prm.n_agents = 2;
    agent_config(&cfg);
    if (adse_loop_init(&prm, &cfg) != ADSE_OK) {
        for (;;) __asm volatile("bkpt #1"); /* configuration error: stop */
    }
    SYST_RVR = reload;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    for (;;) {
        /* Sleep until the tick; PRIMASK closes the check-then-sleep race (WFI still wakes). */
        __asm volatile("cpsid i" ::: "memory");
        while (tick_pending == 0u) { __asm volatile("wfi\n\tcpsie i\n\tisb\n\tcpsid i" ::: "memory"); }
        tick_pending = 0u;
        __asm volatile("cpsie i" ::: "memory");
        (void)adse_loop_tick();
    }
}
