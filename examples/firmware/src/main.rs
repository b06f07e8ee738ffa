//! The firmware image: leg-dynamics' controllers in f32 on an emulated Cortex-M4F.
//!
//! In order, each part streamed as text lines over semihosting (the format is `check.py`'s
//! input; every number is an f32 in Rust's shortest round-trip form):
//!
//! 1. `calibrate`, `dwt`: how QEMU counts (SysTick counts against loops of known length;
//!    whether the DWT cycle counter runs).
//! 2. `run`, `traj`, `run_end`: the paper's manoeuvres in closed loop. A 1 kHz SysTick
//!    interrupt steps the controller on the last measured state (the controller lives in a
//!    `static` `Mutex<RefCell<Option<…>>>`); between ticks `main` integrates the plant
//!    over the period under the torque held (RK4, 10 substeps), publishes the new state
//!    and streams every 10th tick.
//! 3. `controller`, `case`, `fault`: every controller on a torque-limited leg against a
//!    fixed list of NaN, ±inf, overflowing and out-of-range inputs.
//! 4. `count`: instructions per call of every public operation and controller step, over
//!    64 varied states and over the injected inputs, and the stack each call uses.
//! 5. `stack`, `end`: the stack's high-water mark since reset.
//!
//! The exit status (semihosting) is failure if the firmware saw something wrong itself (a
//! missed tick, a non-finite torque, a miscounting clock); `check.py` checks the rest.

#![no_std]
#![no_main]

use core::cell::RefCell;
use core::fmt;
use core::hint::black_box;

use cortex_m::interrupt::{self, Mutex};
use cortex_m::peripheral::{DWT, Peripherals, SYST};
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::{debug, hprintln};
use leg_dynamics::control::{
    ControlLaw, ControlOutput, Controller, Fault, Impedance, ImpedanceFeedforward, ImpedanceGains,
    JointReference, JointState,
};
use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{KneeBend, Leg, LegError, LegParams, Model};
use quadleg_firmware::clock::{self, INSTRUCTIONS_PER_COUNT};
use quadleg_firmware::controllers::{AnyController, Kind};
use quadleg_firmware::plant::{Plant, RATE_HZ, SUBSTEPS, State};
use quadleg_firmware::stack;

#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    hprintln!("panic {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

#[entry]
fn main() -> ! {
    let ok = match Peripherals::take() {
        Some(mut p) => run(&mut p),
        None => false,
    };
    hprintln!("end {}", if ok { "ok" } else { "failed" });
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

fn run(p: &mut Peripherals) -> bool {
    hprintln!(
        "firmware leg-dynamics f32 rate_hz={} substeps={} instructions_per_count={}",
        RATE_HZ,
        SUBSTEPS,
        INSTRUCTIONS_PER_COUNT
    );
    let mut ok = calibrate(p);
    // The legs from parameters the compiler cannot see, as if read from configuration.
    let paper = match Leg::new(black_box(LegParams::<f32>::paper_default())) {
        Ok(leg) => leg,
        Err(_) => return false,
    };
    let limited = match Leg::new(black_box(LegParams {
        torque_limit: Vector3::new(2.0, 2.0, 1.0),
        ..LegParams::paper_default()
    })) {
        Ok(leg) => leg,
        Err(_) => return false,
    };
    {
        use core::mem::size_of;
        use leg_dynamics::control::{ComputedTorque, Feedforward, Pd, PdGravity};
        hprintln!(
            "sizes leg={} pd={} pd_gravity={} feedforward={} computed_torque={} any_controller={}",
            size_of::<Leg<f32>>(),
            size_of::<Pd<f32>>(),
            size_of::<PdGravity<f32>>(),
            size_of::<Feedforward<f32>>(),
            size_of::<ComputedTorque<f32>>(),
            size_of::<AnyController>()
        );
    }
    for r in &RUNS {
        ok &= closed_loop(&mut p.SYST, r, &paper);
    }
    ok &= faults(&limited);
    clock::free_running(&mut p.SYST);
    ok &= counts(&paper);
    clock::stop(&mut p.SYST);
    hprintln!(
        "stack high_water_bytes={} size_bytes={}",
        stack::high_water(),
        stack::size()
    );
    ok
}

/// An f32 3-vector as `x,y,z`.
struct V(Vector3<f32>);

impl fmt::Display for V {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:e},{:e},{:e}", self.0.x, self.0.y, self.0.z)
    }
}

// ---------------------------------------------------------------------------------------
// 1. How QEMU counts.

/// A loop of known length: its name, the function running it and its instructions per
/// iteration.
type KnownLoop = (&'static str, fn(u32), u32);

fn calibrate(p: &mut Peripherals) -> bool {
    clock::free_running(&mut p.SYST);
    let mut ok = true;
    let loops: [KnownLoop; 2] = [
        ("subs_bne", clock::known_loop, 2),
        ("vdiv_vsqrt_ldr_subs_bne", clock::known_mixed_loop, 5),
    ];
    for (name, f, per_iteration) in loops {
        for iterations in [10_000u32, 1_000_000] {
            let t0 = clock::now();
            f(iterations);
            let counts = clock::counts_between(t0, clock::now());
            let instructions = per_iteration * iterations;
            hprintln!(
                "calibrate loop={} iterations={} instructions={} counts={}",
                name,
                iterations,
                instructions,
                counts
            );
            // The loop plus the few instructions of the call and the two reads.
            ok &= counts.abs_diff(instructions / INSTRUCTIONS_PER_COUNT) <= 1;
        }
    }
    p.DCB.enable_trace();
    p.DWT.enable_cycle_counter();
    let c0 = DWT::cycle_count();
    clock::known_loop(10_000);
    let c1 = DWT::cycle_count();
    hprintln!(
        "dwt cyccnt_delta={} over_instructions={}",
        c1.wrapping_sub(c0),
        20_000
    );
    clock::stop(&mut p.SYST);
    ok
}

// ---------------------------------------------------------------------------------------
// 2. The closed loop.

/// One closed-loop run: from rest at `from_deg` (°), hold `to_deg` (°) for 1 s.
struct Run {
    name: &'static str,
    kind: Kind,
    plant: Model,
    from_deg: [f64; 3],
    to_deg: [f64; 3],
}

/// Control ticks of a run (1 s); the run has `TICKS + 1` samples, as leg-sim's.
const TICKS: u32 = 1000;

/// Every `EVERY`-th sample is streamed.
const EVERY: u32 = 10;

/// Step 1 of each of the paper's manoeuvres (`PAPER_MANOEUVRES`) under the paper's PD,
/// manoeuvre 2 also with the simplified plant and under the model-based laws.
const RUNS: [Run; 7] = [
    Run {
        name: "m1_pd",
        kind: Kind::Pd,
        plant: Model::Full,
        from_deg: [0.0, 0.0, 90.0],
        to_deg: [45.0, 0.0, 90.0],
    },
    Run {
        name: "m2_pd",
        kind: Kind::Pd,
        plant: Model::Full,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
    Run {
        name: "m3_pd",
        kind: Kind::Pd,
        plant: Model::Full,
        from_deg: [90.0, 0.0, 90.0],
        to_deg: [90.0, 30.0, 45.0],
    },
    Run {
        name: "m2_pd_simplified_plant",
        kind: Kind::Pd,
        plant: Model::Simplified,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
    Run {
        name: "m2_pd_gravity",
        kind: Kind::PdGravity(Model::Full),
        plant: Model::Full,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
    Run {
        name: "m2_feedforward",
        kind: Kind::Feedforward(Model::Full),
        plant: Model::Full,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
    Run {
        name: "m2_computed_torque",
        kind: Kind::ComputedTorque(Model::Full),
        plant: Model::Full,
        from_deg: [90.0, 0.0, 50.0],
        to_deg: [90.0, 30.0, 50.0],
    },
];

/// What the SysTick interrupt owns: the controller, the reference it tracks, the state it
/// last measured and what it commanded.
struct ControlTask {
    controller: AnyController,
    reference: JointReference<f32>,
    measured: JointState<f32>,
    command: ControlOutput<f32>,
    /// Interrupts served.
    ticks: u32,
}

/// The control task, shared between `main` (which installs it and plays the sensors and
/// actuators) and the SysTick interrupt (which steps it).
static CONTROL: Mutex<RefCell<Option<ControlTask>>> = Mutex::new(RefCell::new(None));

#[exception]
fn SysTick() {
    interrupt::free(|cs| {
        if let Ok(mut task) = CONTROL.borrow(cs).try_borrow_mut()
            && let Some(task) = task.as_mut()
        {
            task.command = task.controller.torque(&task.measured, &task.reference);
            task.ticks += 1;
        }
    });
}

/// The control task's tick count and last command.
fn control_status() -> Option<(u32, ControlOutput<f32>)> {
    interrupt::free(|cs| {
        let task = CONTROL.borrow(cs).try_borrow().ok()?;
        task.as_ref().map(|t| (t.ticks, t.command))
    })
}

/// Sleeps until the control task has served at least `ticks` interrupts.
fn wait_for(ticks: u32) -> Option<(u32, ControlOutput<f32>)> {
    loop {
        let status = control_status()?;
        if status.0 >= ticks {
            return Some(status);
        }
        cortex_m::asm::wfi();
    }
}

fn radians(deg: &[f64; 3]) -> Vector3<f32> {
    Vector3::new(
        deg[0].to_radians() as f32,
        deg[1].to_radians() as f32,
        deg[2].to_radians() as f32,
    )
}

fn closed_loop(syst: &mut SYST, run: &Run, leg: &Leg<f32>) -> bool {
    let plant = Plant {
        leg: *leg,
        model: run.plant,
    };
    let mut state = State {
        q: radians(&run.from_deg),
        qd: Vector3::zeros(),
    };
    let task = ControlTask {
        controller: AnyController::new(run.kind, leg),
        reference: JointReference::hold(radians(&run.to_deg)),
        measured: JointState {
            q: state.q,
            qd: state.qd,
        },
        command: ControlOutput {
            torque: Vector3::zeros(),
            fault: None,
            saturated: false,
            reference_clamped: false,
        },
        ticks: 0,
    };
    interrupt::free(|cs| CONTROL.borrow(cs).replace(Some(task)));
    let (a, b) = (&run.from_deg, &run.to_deg);
    hprintln!(
        "run {} controller={} plant={} from_deg={},{},{} to_deg={},{},{} ticks={} every={}",
        run.name,
        run.kind.name(),
        run.plant,
        a[0],
        a[1],
        a[2],
        b[0],
        b[1],
        b[2],
        TICKS,
        EVERY
    );
    let (mut missed, mut faults, mut busy_max) = (0u32, 0u32, 0u32);
    let mut finite = true;
    clock::ticking_1khz(syst);
    for k in 0..=TICKS {
        // Interrupt k has stepped the controller on the state of tick k.
        let Some((ticks, command)) = wait_for(k + 1) else {
            return false;
        };
        if ticks != k + 1 {
            missed += 1;
        }
        faults += u32::from(command.fault.is_some());
        let sample = state;
        if k < TICKS {
            state = plant.advance(&state, &command.torque);
            finite &= state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite());
            interrupt::free(|cs| {
                if let Some(task) = CONTROL.borrow(cs).borrow_mut().as_mut() {
                    task.measured = JointState {
                        q: state.q,
                        qd: state.qd,
                    };
                }
            });
        }
        // The tick's work, from the interrupt's entry to the new state published.
        busy_max = busy_max.max(clock::counts_into_tick() * INSTRUCTIONS_PER_COUNT);
        if k % EVERY == 0 {
            hprintln!(
                "traj {} {} q={} qd={} tau={}",
                run.name,
                k,
                V(sample.q),
                V(sample.qd),
                V(command.torque)
            );
        }
        // The next interrupt must not have come yet: it would have read a stale state.
        if control_status().is_some_and(|(t, _)| t != k + 1) {
            missed += 1;
        }
    }
    clock::stop(syst);
    interrupt::free(|cs| CONTROL.borrow(cs).replace(None));
    hprintln!(
        "run_end {} busy_max_instructions={} period_instructions={} missed_ticks={} faults={}",
        run.name,
        busy_max,
        (clock::RELOAD_1KHZ + 1) * INSTRUCTIONS_PER_COUNT,
        missed,
        faults
    );
    missed == 0 && faults == 0 && finite
}

// ---------------------------------------------------------------------------------------
// 3. Faults.

/// An injected input: a state and a reference.
struct Case {
    name: &'static str,
    state: JointState<f32>,
    reference: JointReference<f32>,
}

const NAN: f32 = f32::NAN;
const INF: f32 = f32::INFINITY;

fn v(x: f32, y: f32, z: f32) -> Vector3<f32> {
    Vector3::new(x, y, z)
}

fn fault_cases() -> [Case; 15] {
    let q = v(0.3, 0.2, 1.0);
    let qd = v(0.1, -0.2, 0.3);
    let state = JointState { q, qd };
    let near = JointReference {
        q: v(0.32, 0.21, 1.01),
        qd: v(0.0, 0.0, 0.0),
        qdd: v(0.0, 0.0, 0.0),
    };
    let with_q = |q| JointState { q, qd };
    let with_qd = |qd| JointState { q, qd };
    let reference_q = |q| JointReference { q, ..near };
    let case = |name, state, reference| Case {
        name,
        state,
        reference,
    };
    [
        case("nominal", state, near),
        case("saturating", state, reference_q(q + v(1.0, 1.0, 1.0))),
        case("state_q_nan", with_q(v(0.3, NAN, 1.0)), near),
        case("state_q_inf", with_q(v(0.3, 0.2, INF)), near),
        case("state_qd_nan", with_qd(v(NAN, -0.2, 0.3)), near),
        case("state_qd_neg_inf", with_qd(v(0.1, -INF, 0.3)), near),
        case("ref_q_nan", state, reference_q(v(0.32, NAN, 1.01))),
        case("ref_q_inf", state, reference_q(v(INF, 0.21, 1.01))),
        case(
            "ref_qd_neg_inf",
            state,
            JointReference {
                qd: v(0.0, -INF, 0.0),
                ..near
            },
        ),
        case(
            "ref_qdd_nan",
            state,
            JointReference {
                qdd: v(0.0, 0.0, NAN),
                ..near
            },
        ),
        case(
            "ref_q_beyond_limits",
            state,
            reference_q(v(10.0, -10.0, 4.0)),
        ),
        case(
            "state_q_beyond_8192",
            with_q(v(1.0e4, -2.0e4, 9000.0)),
            near,
        ),
        case("state_q_3e38", with_q(v(3.0e38, 0.2, 1.0)), near),
        case("state_qd_1e20", with_qd(v(1.0e20, 1.0e20, 1.0e20)), near),
        case(
            "ref_qd_1e20",
            state,
            JointReference {
                qd: v(1.0e20, 1.0e20, 1.0e20),
                ..near
            },
        ),
    ]
}

fn fault_name(fault: Option<Fault>) -> &'static str {
    match fault {
        None => "none",
        Some(Fault::NonFiniteState) => "NonFiniteState",
        Some(Fault::NonFiniteReference) => "NonFiniteReference",
        Some(Fault::NonFiniteTorque) => "NonFiniteTorque",
        Some(_) => "other",
    }
}

fn faults(leg: &Leg<f32>) -> bool {
    let cases = fault_cases();
    let limit = leg.params().torque_limit;
    hprintln!("fault_leg torque_limit={}", V(limit));
    for c in &cases {
        hprintln!(
            "case {} q={} qd={} ref_q={} ref_qd={} ref_qdd={}",
            c.name,
            V(c.state.q),
            V(c.state.qd),
            V(c.reference.q),
            V(c.reference.qd),
            V(c.reference.qdd)
        );
    }
    let mut ok = true;
    for kind in Kind::ALL {
        let controller = AnyController::new(kind, leg);
        hprintln!(
            "controller {} damping={}",
            kind.name(),
            V(controller.fallback_damping())
        );
        for c in &cases {
            let out = controller.torque(black_box(&c.state), black_box(&c.reference));
            ok &= out
                .torque
                .iter()
                .zip(limit.iter())
                .all(|(t, l)| t.is_finite() && t.abs() <= *l);
            hprintln!(
                "fault {} {} fault={} saturated={} clamped={} tau={}",
                kind.name(),
                c.name,
                fault_name(out.fault),
                u8::from(out.saturated),
                u8::from(out.reference_clamped),
                V(out.torque)
            );
        }
    }
    ok
}

// ---------------------------------------------------------------------------------------
// 4. Instruction counts.

/// Calls per measurement: a count is `(counts of REPS calls − counts of REPS empty
/// iterations) × 40 / REPS`, within ±80/REPS = ±0.3 of the exact integer, which it is
/// rounded to.
const REPS: u32 = 256;

/// Varied states per operation.
const STATES: u32 = 64;

/// The inputs of every operation: a state, a third vector (the torque of forward dynamics,
/// the acceleration of inverse dynamics) and a reference.
#[derive(Debug, Clone, Copy)]
struct Sample {
    state: JointState<f32>,
    u: Vector3<f32>,
    reference: JointReference<f32>,
}

/// xorshift32.
struct Rng(u32);

impl Rng {
    fn uniform(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        lo + (hi - lo) * ((self.0 >> 8) as f32 / 16_777_216.0)
    }

    fn angles(&mut self) -> Vector3<f32> {
        v(
            self.uniform(-3.0, 3.0),
            self.uniform(-1.5, 1.5),
            self.uniform(0.2, 2.9),
        )
    }

    fn vector(&mut self, bound: f32) -> Vector3<f32> {
        v(
            self.uniform(-bound, bound),
            self.uniform(-bound, bound),
            self.uniform(-bound, bound),
        )
    }
}

/// The `i`-th varied state: angles across the workspace (within the joint limits), speeds
/// to 5 rad/s, torques to 2 N m, references within the limits.
fn sample(i: u32) -> Sample {
    let mut r = Rng(i.wrapping_add(1).wrapping_mul(0x9E37_79B9) | 1);
    Sample {
        state: JointState {
            q: r.angles(),
            qd: r.vector(5.0),
        },
        u: r.vector(2.0),
        reference: JointReference {
            q: r.angles(),
            qd: r.vector(2.0),
            qdd: r.vector(20.0),
        },
    }
}

/// An injected input: its name and how it changes a sample.
type Injection = (&'static str, fn(&mut Sample));

/// The injected inputs: sample 0 with one component replaced.
const INJECTED: [Injection; 12] = [
    ("q_nan", |s| s.state.q.y = NAN),
    ("q_inf", |s| s.state.q.y = INF),
    ("q_neg_inf", |s| s.state.q.z = -INF),
    ("q_beyond_8192", |s| s.state.q.y = 8192.5),
    ("q_1e9", |s| s.state.q.y = 1.0e9),
    ("q_3e38", |s| s.state.q.y = 3.0e38),
    ("qd_nan", |s| s.state.qd.x = NAN),
    ("qd_inf", |s| s.state.qd.x = INF),
    ("u_nan", |s| s.u.y = NAN),
    ("ref_q_nan", |s| s.reference.q.y = NAN),
    ("ref_qd_inf", |s| s.reference.qd.x = INF),
    ("ref_q_beyond_limits", |s| {
        s.reference.q = v(10.0, -10.0, 4.0)
    }),
];

/// SysTick counts of `REPS` calls of `op` on `s`, each on inputs the compiler must reload
/// and with a result it must produce. Not inlined: one copy of the loop per operation, the
/// same for every input it is measured on.
#[inline(never)]
fn counts_of<O>(s: &Sample, op: impl Fn(&Sample) -> O) -> u32 {
    let t0 = clock::now();
    for _ in 0..REPS {
        black_box(op(black_box(s)));
    }
    clock::counts_between(t0, clock::now())
}

/// Instructions per call, beyond the loop's own (`base` counts).
fn per_call(counts: u32, base: u32) -> u32 {
    (counts.saturating_sub(base) * INSTRUCTIONS_PER_COUNT + REPS / 2) / REPS
}

/// Measures `op` over the varied states and the injected inputs and prints one `count`
/// line: nominal mean, min and max, each injected input's count, and the stack one call
/// uses.
#[inline(always)]
fn measure<O>(name: &str, base: u32, op: impl Fn(&Sample) -> O + Copy) {
    let (mut sum, mut min, mut max) = (0u32, u32::MAX, 0u32);
    for i in 0..STATES {
        let n = per_call(counts_of(&sample(i), op), base);
        sum += n;
        min = min.min(n);
        max = max.max(n);
    }
    let mut injected = [0u32; INJECTED.len()];
    for (n, (_, inject)) in injected.iter_mut().zip(INJECTED) {
        let mut s = sample(0);
        inject(&mut s);
        *n = per_call(counts_of(&s, op), base);
    }
    let s0 = sample(0);
    let depth = stack::depth_of(|| {
        black_box(op(black_box(&s0)));
    });
    hprintln!(
        "count {} nominal_mean={} nominal_min={} nominal_max={} stack_bytes={} {}",
        name,
        sum as f32 / STATES as f32,
        min,
        max,
        depth,
        Injected(&injected)
    );
}

/// The injected inputs' counts as `name=count` pairs.
struct Injected<'a>(&'a [u32; INJECTED.len()]);

impl fmt::Display for Injected<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, ((name, _), n)) in INJECTED.iter().zip(self.0).enumerate() {
            let separator = if i == 0 { "" } else { " " };
            write!(f, "{separator}{name}={n}")?;
        }
        Ok(())
    }
}

#[inline(never)]
fn nothing(_: &Leg<f32>, _: &Sample) -> Vector3<f32> {
    Vector3::zeros()
}

/// `Leg::at`: the sines and cosines of the three angles (stored, as a caller keeping the
/// configuration would).
#[inline(never)]
fn at(leg: &Leg<f32>, s: &Sample) {
    black_box(leg.at(&s.state.q));
}

#[inline(never)]
fn forward_kinematics(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.forward_kinematics(&s.state.q)
}

#[inline(never)]
fn jacobian(leg: &Leg<f32>, s: &Sample) -> Matrix3<f32> {
    leg.jacobian(&s.state.q)
}

#[inline(never)]
fn coriolis_torque(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.coriolis_torque(&s.state.q, &s.state.qd)
}

#[inline(never)]
fn mass_matrix(leg: &Leg<f32>, s: &Sample) -> Matrix3<f32> {
    leg.mass_matrix(&s.state.q)
}

#[inline(never)]
fn gravity_torque(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.gravity_torque(&s.state.q)
}

#[inline(never)]
fn forward_dynamics_full(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.forward_dynamics(&s.state.q, &s.state.qd, &s.u, None, Model::Full)
}

#[inline(never)]
fn forward_dynamics_simplified(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.forward_dynamics(&s.state.q, &s.state.qd, &s.u, None, Model::Simplified)
}

#[inline(never)]
fn inverse_dynamics_full(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.inverse_dynamics(&s.state.q, &s.state.qd, &s.u, None, Model::Full)
}

#[inline(never)]
fn inverse_dynamics_simplified(leg: &Leg<f32>, s: &Sample) -> Vector3<f32> {
    leg.inverse_dynamics(&s.state.q, &s.state.qd, &s.u, None, Model::Simplified)
}

/// Inverse kinematics of the foot at `q` (forward kinematics first: what the count
/// measures beyond `forward_kinematics` is inverse kinematics).
#[inline(never)]
fn inverse_kinematics_of_fk(leg: &Leg<f32>, s: &Sample) -> Result<Vector3<f32>, LegError> {
    leg.inverse_kinematics(&leg.forward_kinematics(&s.state.q), KneeBend::Positive)
}

/// Statics: the ground force that holds the leg at rest at `q` under the torque `u`.
#[inline(never)]
fn static_foot_force(leg: &Leg<f32>, s: &Sample) -> Result<Vector3<f32>, LegError> {
    leg.at(&s.state.q).static_foot_force(&s.u)
}

/// Cartesian impedance with gravity compensation and a stance force, as the force study
/// runs it.
fn impedance(leg: &Leg<f32>, model: Model) -> Option<Impedance<f32>> {
    let gains = ImpedanceGains::new(
        black_box(Vector3::repeat(2000.0)),
        black_box(Vector3::repeat(50.0)),
        ImpedanceFeedforward::Gravity,
        black_box(Vector3::new(0.7, 0.7, 0.12)),
    )
    .and_then(|g| g.with_foot_force(black_box(Vector3::new(0.0, 0.0, 44.1))))
    .ok()?;
    Some(Impedance::new(leg, model, gains))
}

#[inline(never)]
fn step<C: Controller<f32>>(controller: &C, s: &Sample) -> ControlOutput<f32> {
    controller.torque(&s.state, &s.reference)
}

/// A controller's bare law, without the guard: what the guard costs is the difference.
#[inline(never)]
fn law<L: ControlLaw<f32>>(law: &L, s: &Sample) -> Vector3<f32> {
    law.torque(&s.state, &s.reference)
}

fn measure_controller(kind: Kind, leg: &Leg<f32>, base: u32) {
    use leg_dynamics::control::{
        ComputedTorque, ComputedTorqueGains, Feedforward, Pd, PdGains, PdGravity,
    };
    let gains = black_box(PdGains::paper_default());
    let name = kind.name();
    // Each law as its own type (no dispatch), built from the opaque leg and gains.
    match kind {
        Kind::Pd => {
            let c = Pd::new(leg, gains);
            measure(name, base, |s| step(&c, s));
            measure("pd_law_unguarded", base, |s| law(c.law(), s));
        }
        Kind::PdGravity(model) => {
            let c = PdGravity::new(leg, model, gains);
            measure(name, base, |s| step(&c, s));
        }
        Kind::Feedforward(model) => {
            let c = Feedforward::new(leg, model, gains);
            measure(name, base, |s| step(&c, s));
        }
        Kind::ComputedTorque(model) => {
            let gains = black_box(ComputedTorqueGains::comparison_default());
            let c = ComputedTorque::new(leg, model, gains);
            measure(name, base, |s| step(&c, s));
            if model == Model::Full {
                measure("computed_torque_full_law_unguarded", base, |s| {
                    law(c.law(), s)
                });
            }
        }
    }
}

fn counts(leg: &Leg<f32>) -> bool {
    let base = counts_of(&sample(0), |_| ());
    hprintln!(
        "count_method reps={} states={} loop_instructions={}",
        REPS,
        STATES,
        base * INSTRUCTIONS_PER_COUNT / REPS
    );
    measure("call_overhead", base, |s| nothing(leg, s));
    measure("trig_leg_at", base, |s| at(leg, s));
    measure("forward_kinematics", base, |s| forward_kinematics(leg, s));
    measure("jacobian", base, |s| jacobian(leg, s));
    measure("mass_matrix", base, |s| mass_matrix(leg, s));
    measure("coriolis_torque", base, |s| coriolis_torque(leg, s));
    measure("gravity_torque", base, |s| gravity_torque(leg, s));
    measure("forward_dynamics_full", base, |s| {
        forward_dynamics_full(leg, s)
    });
    measure("forward_dynamics_simplified", base, |s| {
        forward_dynamics_simplified(leg, s)
    });
    measure("inverse_dynamics_full", base, |s| {
        inverse_dynamics_full(leg, s)
    });
    measure("inverse_dynamics_simplified", base, |s| {
        inverse_dynamics_simplified(leg, s)
    });
    for kind in Kind::ALL {
        measure_controller(kind, leg, base);
    }
    measure("inverse_kinematics_of_fk", base, |s| {
        inverse_kinematics_of_fk(leg, s)
    });
    measure("static_foot_force", base, |s| static_foot_force(leg, s));
    for (name, model) in [
        ("impedance_full", Model::Full),
        ("impedance_simplified", Model::Simplified),
    ] {
        let Some(c) = impedance(leg, model) else {
            return false;
        };
        measure(name, base, |s| step(&c, s));
    }
    true
}
