//! leg-dynamics' controllers as Cortex-M4F firmware, run under QEMU (`mps2-an386`).
//!
//! The images of this crate, all `thumbv7em-none-eabihf`, f32, `leg-dynamics` with
//! `default-features = false, features = ["libm"]`:
//!
//! - `quadleg-firmware` (`src/main.rs`): the paper's manoeuvres in closed loop, the
//!   controller stepped by a 1 kHz SysTick interrupt and the plant integrated on the target
//!   between ticks; the guard's answers to injected NaN, ±inf and out-of-range inputs;
//!   instruction counts and stack depths of every operation and controller step; the stack's
//!   high-water mark. Everything is streamed as text lines over semihosting and checked on
//!   the host by `check.py` (run by `run.sh`).
//! - `image-none`, `image-pd`, `image-pd-gravity`, `image-feedforward`,
//!   `image-computed-torque` (`src/bin/`): one controller each, built from a leg at start-up
//!   and stepped, with no formatting and a panic handler that does not link
//!   ([`panic_never!`]): they link only if no panic path survives in the controller's step
//!   and construction, and their sections are the controller's cost in flash and RAM.
//!
//! This library holds what the images share. Under `qemu-system-arm -icount shift=0` one
//! guest instruction takes one nanosecond of virtual time, so the SysTick counter
//! ([`clock`]) counts instructions; QEMU models no cycle counter (DWT `CYCCNT` reads 0).

#![no_std]

pub mod clock;
pub mod controllers;
pub mod plant;
pub mod stack;
pub mod step_image;
