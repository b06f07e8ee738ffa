//! One-controller image: no controller: the runtime, the leg's validation and the exit, the baseline of the other images.
//! Links only if no panic path survives (`panic_never!`); see `step_image`.

#![no_std]
#![no_main]

quadleg_firmware::panic_never!();

#[cortex_m_rt::entry]
fn main() -> ! {
    quadleg_firmware::step_image::run(|_| None::<leg_dynamics::control::Pd<f32>>)
}
