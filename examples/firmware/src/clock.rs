//! SysTick as the control loop's 1 kHz tick and as an instruction counter.
//!
//! QEMU's `mps2-an386` clocks SysTick from the 25 MHz system clock (`CLKSOURCE = 1`). Under
//! `-icount shift=0` the virtual clock advances one nanosecond per guest instruction, so one
//! SysTick count is exactly [`INSTRUCTIONS_PER_COUNT`] = 40 instructions, whatever they are:
//! QEMU counts instructions, not cycles ([`known_loop`] and [`known_mixed_loop`] check both).

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

/// The SysTick core clock of QEMU's `mps2-an386` (Hz).
pub const CORE_CLOCK_HZ: u32 = 25_000_000;

/// Guest instructions per SysTick count under `-icount shift=0`: 10⁹ ns/s over
/// [`CORE_CLOCK_HZ`].
pub const INSTRUCTIONS_PER_COUNT: u32 = 1_000_000_000 / CORE_CLOCK_HZ;

/// SysTick's counter is 24 bits wide.
const MASK: u32 = 0x00FF_FFFF;

/// Reload value of a 1 kHz tick: one millisecond of core clock.
pub const RELOAD_1KHZ: u32 = CORE_CLOCK_HZ / 1000 - 1;

/// Runs SysTick from the core clock over its whole 24-bit range, without interrupt: a
/// free-running down-counter for [`now`] and [`counts_between`] (it wraps every
/// 2²⁴ counts, 671 ms or 671 million instructions).
pub fn free_running(syst: &mut SYST) {
    start(syst, MASK, false);
}

/// Runs SysTick from the core clock at 1 kHz with its interrupt: the control loop's tick.
pub fn ticking_1khz(syst: &mut SYST) {
    start(syst, RELOAD_1KHZ, true);
}

fn start(syst: &mut SYST, reload: u32, interrupt: bool) {
    syst.disable_counter();
    syst.disable_interrupt();
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(reload);
    syst.clear_current();
    if interrupt {
        syst.enable_interrupt();
    }
    syst.enable_counter();
}

/// Stops SysTick and its interrupt.
pub fn stop(syst: &mut SYST) {
    syst.disable_interrupt();
    syst.disable_counter();
}

/// The current value of the down-counter.
#[inline(always)]
pub fn now() -> u32 {
    SYST::get_current()
}

/// Counts elapsed from the reading `start` to the later reading `end` of the free-running
/// counter (less than one wrap apart).
#[inline(always)]
pub fn counts_between(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & MASK
}

/// Counts elapsed since the last reload of a [`ticking_1khz`] counter.
#[inline(always)]
pub fn counts_into_tick() -> u32 {
    RELOAD_1KHZ - now()
}

/// Runs `iterations` (≥ 1) of `subs; bne`: `2 × iterations` instructions.
#[inline(never)]
pub fn known_loop(iterations: u32) {
    // SAFETY: a register-only loop; it touches no memory and leaves the stack alone.
    unsafe {
        core::arch::asm!(
            "0:",
            "subs {n}, #1",
            "bne 0b",
            n = inout(reg) iterations => _,
            options(nomem, nostack),
        );
    }
}

/// Runs `iterations` (≥ 1) of five instructions whose costs on a real Cortex-M4F range
/// from 1 to 14 cycles (`vdiv.f32` and `vsqrt.f32` 14 each, `ldr` 2, `subs` 1, a taken
/// `bne` 2 to 4): `5 × iterations` instructions, which QEMU counts as such.
#[inline(never)]
pub fn known_mixed_loop(iterations: u32) {
    let word = 0u32;
    // SAFETY: reads one word of a local; the rest is registers.
    unsafe {
        core::arch::asm!(
            "0:",
            "vdiv.f32 s0, s0, s1",
            "vsqrt.f32 s1, s1",
            "ldr {t}, [{p}]",
            "subs {n}, #1",
            "bne 0b",
            n = inout(reg) iterations => _,
            p = in(reg) &word,
            t = out(reg) _,
            out("s0") _,
            out("s1") _,
            options(readonly, nostack),
        );
    }
}
