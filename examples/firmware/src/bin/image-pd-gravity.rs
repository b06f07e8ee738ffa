//! One-controller image: PD with gravity compensation, full internal model, the paper's gains.
//! Links only if no panic path survives (`panic_never!`); see `step_image`.

#![no_std]
#![no_main]

use leg_dynamics::Model;
use leg_dynamics::control::{PdGains, PdGravity};

quadleg_firmware::panic_never!();

#[cortex_m_rt::entry]
fn main() -> ! {
    quadleg_firmware::step_image::run(|leg| {
        Some(PdGravity::new(leg, Model::Full, PdGains::paper_default()))
    })
}
