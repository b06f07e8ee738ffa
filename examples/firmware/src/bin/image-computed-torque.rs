//! One-controller image: computed torque, full internal model, the comparison gains (900 s⁻², 60 s⁻¹).
//! Links only if no panic path survives (`panic_never!`); see `step_image`.

#![no_std]
#![no_main]

use leg_dynamics::Model;
use leg_dynamics::control::{ComputedTorque, ComputedTorqueGains};

quadleg_firmware::panic_never!();

#[cortex_m_rt::entry]
fn main() -> ! {
    quadleg_firmware::step_image::run(|leg| {
        Some(ComputedTorque::new(
            leg,
            Model::Full,
            ComputedTorqueGains::comparison_default(),
        ))
    })
}
