//! The coarse engine cycle of bigend on a Cortex-M4F: QEMU's `mps2-an386`
//! board, f32, static buffers, no allocator.
//!
//! Runs one engine cycle of `fixtures/hp-steel-12500-coarse.toml` (48 × 8
//! nodes, 360 steps of 2°: film, linear contact and load balance of every
//! step) through `bigend_embedded::cycle::run`, the code the host tests
//! and the bench run, and prints over semihosting, one `key=value` per
//! line (read by `embedded/examples/check_firmware.rs`):
//!
//! - the figures: MOFT and POFP with their crank angles, the largest
//!   eccentricity ratio and asperity pressure, Newton iterations, halvings;
//! - the instructions per step, from the SysTick counter under QEMU's
//!   `-icount shift=0` (one instruction per nanosecond of virtual time; the
//!   board's 1 MHz reference clock makes one tick 1000 instructions, a wrap
//!   of the 24-bit counter 16.8 billion), with a calibration loop of known
//!   length printed beside them.
//!
//! Exits through semihosting: 0 when the cycle ran, 1 when it failed.

#![no_std]
#![no_main]

use bigend_embedded::case;
use bigend_embedded::cycle::{self, Buffers, StepRecord};
use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{SCB, SYST};
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::{debug, hprintln};
use panic_semihosting as _;

/// The SysTick counter's period: it counts down through 24 bits, and its
/// exception counts the wraps.
const WRAP: u32 = 1 << 24;
/// Instructions per SysTick tick: 1 instruction per ns (`-icount shift=0`)
/// on the board's 1 MHz reference clock (the calibration loop checks it).
const INSTRUCTIONS_PER_TICK: u64 = 1000;
/// Argument of the calibration loop: `cortex_m::asm::delay(n)` runs `n + 1`
/// iterations of two instructions (`subs`, `bne`).
const CALIBRATION_CYCLES: u32 = 4_000_000;

/// Wraps of the SysTick counter so far (its exception counts them).
static WRAPS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// Ticks since the counter started: wraps and the current count, read
/// again if the exception came between the reads; a wrap whose exception
/// is still pending counts when the count was read after the reload.
fn now() -> u64 {
    loop {
        let wraps = WRAPS.load(Ordering::Relaxed);
        let current = SYST::get_current();
        let pending = SCB::is_pendst_pending();
        if WRAPS.load(Ordering::Relaxed) == wraps {
            let wraps = wraps + u32::from(pending && current > WRAP / 2);
            return u64::from(wraps) * u64::from(WRAP) + u64::from(WRAP - 1 - current);
        }
    }
}

#[entry]
fn main() -> ! {
    static mut BUFFERS: Buffers<f32> = Buffers::filled(0.0);

    let Some(peripherals) = cortex_m::Peripherals::take() else {
        hprintln!("error=peripherals already taken");
        debug::exit(debug::EXIT_FAILURE);
        unreachable_exit()
    };
    let mut syst = peripherals.SYST;
    syst.set_clock_source(SystClkSource::External);
    syst.set_reload(WRAP - 1);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    // The first tick loads the reload value (from the cleared 0, without an
    // exception): count from there.
    while SYST::get_current() == 0 {}

    // Calibration: a loop of known length, in ticks.
    let t0 = now();
    cortex_m::asm::delay(CALIBRATION_CYCLES);
    let calibration = now() - t0;

    let (film, memory) = BUFFERS.split();

    let (mut total, mut max, mut max_at, mut max_iterations) = (0u64, 0u64, 0.0f32, 0u32);
    let start = now();
    let mut last = start;
    let result = cycle::run(film, memory, |step: &StepRecord<f32>| {
        let t = now() - last;
        total += t;
        if t > max {
            (max, max_at, max_iterations) = (t, step.crank_deg, step.iterations);
        }
        last = now();
    });
    let cycle_ticks = now() - start;
    let steps = case::STEPS as u64;
    hprintln!(
        "case=hp-steel-12500-coarse grid={}x{} steps={} scalar=f32",
        case::N_THETA,
        case::N_Z,
        steps
    );
    hprintln!(
        "calibration_loop_instructions={}",
        2 * (u64::from(CALIBRATION_CYCLES) + 1)
    );
    hprintln!("calibration_ticks={}", calibration);
    match result {
        Ok(f) => {
            hprintln!("moft_m={:e}", f.moft);
            hprintln!("moft_crank_deg={}", f.moft_crank_deg);
            hprintln!("pofp_pa={:e}", f.pofp);
            hprintln!("pofp_crank_deg={}", f.pofp_crank_deg);
            hprintln!("max_eccentricity_ratio={}", f.max_eccentricity_ratio);
            hprintln!("max_asperity_pressure_pa={:e}", f.max_asperity_pressure);
            hprintln!("newton_iterations={}", f.newton_iterations);
            hprintln!("step_halvings={}", f.step_halvings);
            hprintln!("cycle_instructions={}", cycle_ticks * INSTRUCTIONS_PER_TICK);
            hprintln!(
                "step_instructions_mean={}",
                total * INSTRUCTIONS_PER_TICK / steps
            );
            hprintln!("step_instructions_max={}", max * INSTRUCTIONS_PER_TICK);
            hprintln!("step_instructions_max_crank_deg={}", max_at);
            hprintln!("step_instructions_max_iterations={}", max_iterations);
            debug::exit(debug::EXIT_SUCCESS);
        }
        Err(e) => {
            hprintln!(
                "error=step ending at {} deg failed: {}",
                e.crank_deg,
                e.error
            );
            debug::exit(debug::EXIT_FAILURE);
        }
    }
    unreachable_exit()
}

/// After a semihosting exit (QEMU stops there).
fn unreachable_exit() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}
