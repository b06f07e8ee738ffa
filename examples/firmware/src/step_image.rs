//! The body of the one-controller images (`src/bin/image-*.rs`): a leg validated from
//! parameters the compiler cannot see, one controller built from it and stepped, nothing
//! else. Each image's panic handler is [`panic_never!`], so that it links only if no panic
//! path is left in what it runs.

use core::hint::black_box;

use cortex_m_semihosting::debug;
use leg_dynamics::control::{Controller, JointReference, JointState};
use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegParams};

/// Steps each image runs.
const STEPS: u32 = 8;

/// A panic handler that calls a function no one defines: an image whose optimised code still
/// has a path to a panic fails to link, naming `a_panic_path_is_linked_into_this_image`;
/// one with none drops the handler and links (the technique of the `panic-never` crate).
/// Release builds only: unoptimised code keeps panic paths that optimisation proves dead,
/// so a debug build gets a handler that exits with failure instead.
#[macro_export]
macro_rules! panic_never {
    () => {
        #[cfg(debug_assertions)]
        #[panic_handler]
        fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
            cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_FAILURE);
            loop {
                cortex_m::asm::wfi();
            }
        }

        #[cfg(not(debug_assertions))]
        #[panic_handler]
        fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
            unsafe extern "Rust" {
                fn a_panic_path_is_linked_into_this_image() -> !;
            }
            // SAFETY: never runs; an image in which it could does not link.
            unsafe { a_panic_path_is_linked_into_this_image() }
        }
    };
}

/// Validates the paper's leg from parameters passed through [`black_box`] (as if read from
/// configuration, so that none is folded into the code), builds the controller with
/// `build` (or none, for the baseline image) and steps it [`STEPS`] times on states and
/// references the compiler cannot see; exits through semihosting with success if every
/// torque was finite and within `±τ_max`.
pub fn run<C: Controller<f32>>(build: impl FnOnce(&Leg<f32>) -> Option<C>) -> ! {
    let ok = match Leg::new(black_box(LegParams::<f32>::paper_default())) {
        Ok(leg) => match build(&leg) {
            Some(controller) => steps_are_sound(&leg, &controller),
            None => true,
        },
        Err(_) => false,
    };
    #[cfg(feature = "panic-canary")]
    let ok = ok && black_box(Some(ok)).unwrap();
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

fn steps_are_sound<C: Controller<f32>>(leg: &Leg<f32>, controller: &C) -> bool {
    let limit = leg.params().torque_limit;
    let mut ok = true;
    for i in 0..STEPS {
        let x = i as f32 * 0.1;
        let state = black_box(JointState {
            q: Vector3::new(x, 0.2 - x, 0.5 + x),
            qd: Vector3::new(0.1, -x, 0.3),
        });
        let reference = black_box(JointReference::hold(Vector3::new(0.3, 0.4, 1.0)));
        let out = controller.torque(&state, &reference);
        let t = &out.torque;
        ok &= [t.x, t.y, t.z]
            .iter()
            .zip([limit.x, limit.y, limit.z])
            .all(|(t, l)| t.is_finite() && t.abs() <= l);
    }
    ok
}
