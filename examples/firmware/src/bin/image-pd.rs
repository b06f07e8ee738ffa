//! One-controller image: PD (Eq. 30) with the paper's gains.
//! Links only if no panic path survives (`panic_never!`); see `step_image`.

#![no_std]
#![no_main]

use leg_dynamics::control::{Pd, PdGains};

quadleg_firmware::panic_never!();

#[cortex_m_rt::entry]
fn main() -> ! {
    quadleg_firmware::step_image::run(|leg| Some(Pd::new(leg, PdGains::paper_default())))
}
