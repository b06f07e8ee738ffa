#!/usr/bin/env python3
"""Builds the firmware images, runs them under QEMU and checks what they print.

Standard library only. From examples/firmware (run.sh calls it):

1. Checks the crate with cargo fmt and clippy (-D warnings), then builds every image (release: opt-level 3, fat LTO, one codegen unit). The one-controller
   images carry a panic handler that does not link, so the build itself is the check that no
   panic path survives in them; a build with the `panic-canary` feature (an `unwrap` added)
   must fail to link, which shows the check can fail.
2. Runs the firmware image twice under QEMU (`-icount shift=0`, through cargo's runner from
   .cargo/config.toml) with a timeout; the two outputs must be identical byte for byte,
   instruction counts included. Runs each one-controller image, which must exit 0.
3. Checks the closed-loop trajectories against leg-sim's f64 runs of the same scenarios
   (|Δq| ≤ 1e-3 rad at every streamed sample), the guard's answers to the injected inputs,
   the calibration of the instruction counter, the worst case (no injected input costs more
   than 2× an operation's nominal count), and the images: no allocator, no libm
   trigonometry, no panic machinery in the one-controller images, the computed-torque
   image's `.text` within 10 KB.
4. Writes the tables of BENCHMARKS.md's firmware section to target/firmware-report.md.

The reference runs use the leg-sim binary named by $LEG_SIM, else one built here with
`cargo build --release -p leg-sim`.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
TARGET = HERE / "target"
ELF_DIR = TARGET / "thumbv7em-none-eabihf" / "release"
WORK = TARGET / "firmware-check"
REPORT = TARGET / "firmware-report.md"

FIRMWARE = "quadleg-firmware"
IMAGES = ["image-none", "image-pd", "image-pd-gravity", "image-feedforward", "image-computed-torque"]
QEMU_TIMEOUT_S = 120

TOLERANCE_RAD = 1e-3

# The targets (instructions per call, f32, opt-level 3; bytes).
TARGET_INSTRUCTIONS = {"computed_torque_full": 350, "forward_dynamics_full": 250, "pd": 100}
TARGET_WORST_RATIO = 2.0
TARGET_CT_TEXT_BYTES = 10 * 1024
ESTIMATE_MHZ = 168

# The closed-loop runs the firmware must make: step 1 of the paper's manoeuvres
# (leg-sim's PAPER_MANOEUVRES) under the paper's PD, and manoeuvre 2 with the simplified
# plant and under the model-based laws (full internal model, leg-sim's default gains).
M1 = ([0.0, 0.0, 90.0], [45.0, 0.0, 90.0])
M2 = ([90.0, 0.0, 50.0], [90.0, 30.0, 50.0])
M3 = ([90.0, 0.0, 90.0], [90.0, 30.0, 45.0])
RUNS = {
    # name: (controller kind, internal model, plant, (from, to), scenario file in the repo)
    "m1_pd": ("pd", None, "full", M1, None),
    "m2_pd": ("pd", None, "full", M2, "scenarios/paper_manoeuvre2_step1.toml"),
    "m3_pd": ("pd", None, "full", M3, None),
    "m2_pd_simplified_plant": ("pd", None, "simplified", M2, None),
    "m2_pd_gravity": ("pd_gravity", "full", "full", M2, None),
    "m2_feedforward": ("feedforward", "full", "full", M2, None),
    "m2_computed_torque": ("computed_torque", "full", "full", M2, None),
}

CONTROLLERS = [
    "pd",
    "pd_gravity_full",
    "feedforward_full",
    "computed_torque_full",
    "pd_gravity_simplified",
    "feedforward_simplified",
    "computed_torque_simplified",
]

# Operations whose instruction counts the firmware reports, in table order.
OPERATIONS = [
    ("call_overhead", "an empty function of the same shape (call, return, result stored)"),
    ("trig_leg_at", "`Leg::at`: sin and cos of the three angles"),
    ("forward_kinematics", "`forward_kinematics`"),
    ("jacobian", "`jacobian`"),
    ("mass_matrix", "`mass_matrix`"),
    ("coriolis_torque", "`coriolis_torque`"),
    ("gravity_torque", "`gravity_torque`"),
    ("forward_dynamics_full", "`forward_dynamics`, full"),
    ("forward_dynamics_simplified", "`forward_dynamics`, simplified"),
    ("inverse_dynamics_full", "`inverse_dynamics`, full"),
    ("inverse_dynamics_simplified", "`inverse_dynamics`, simplified"),
    ("pd", "`Pd` step"),
    ("pd_law_unguarded", "`PdLaw` alone (no guard)"),
    ("pd_gravity_full", "`PdGravity` step, full"),
    ("pd_gravity_simplified", "`PdGravity` step, simplified"),
    ("feedforward_full", "`Feedforward` step, full"),
    ("feedforward_simplified", "`Feedforward` step, simplified"),
    ("computed_torque_full", "`ComputedTorque` step, full"),
    ("computed_torque_full_law_unguarded", "`ComputedTorqueLaw` alone, full (no guard)"),
    ("computed_torque_simplified", "`ComputedTorque` step, simplified"),
    ("impedance_full", "`Impedance` step, full (gravity compensation, a stance force)"),
    ("impedance_simplified", "`Impedance` step, simplified"),
    ("inverse_kinematics_of_fk", "`forward_kinematics` then `inverse_kinematics` (knee positive)"),
    ("static_foot_force", "`static_foot_force`, `J⁻ᵀ (G − u)`"),
]
NON_FINITE_INJECTIONS = [
    "q_nan", "q_inf", "q_neg_inf", "qd_nan", "qd_inf", "u_nan", "ref_q_nan", "ref_qd_inf",
]
RANGE_INJECTIONS = ["q_beyond_8192", "q_1e9", "q_3e38", "ref_q_beyond_limits"]


class Checks:
    """Named checks, each passed or failed with a reason."""

    def __init__(self) -> None:
        self.passed = 0
        self.failures: list[str] = []

    def check(self, ok: bool, what: str, detail: str = "") -> bool:
        if ok:
            self.passed += 1
            print(f"ok    {what}")
        else:
            self.failures.append(f"{what}: {detail}")
            print(f"FAIL  {what}: {detail}")
        return ok


def log(msg: str) -> None:
    print(f"--> {msg}", flush=True)


def firmware_env() -> dict[str, str]:
    # The firmware has its own workspace, lock file and profile: its own target directory,
    # whatever the caller's CARGO_TARGET_DIR.
    env = dict(os.environ)
    env["CARGO_TARGET_DIR"] = str(TARGET)
    return env


def cargo_firmware(*args: str, timeout: float | None = None) -> subprocess.CompletedProcess[str]:
    """`cargo ARGS` in the crate; on a timeout the whole process group (cargo and the QEMU
    it runs) is killed and subprocess.TimeoutExpired raised."""
    command = ["cargo", *args]
    with subprocess.Popen(
        command, cwd=HERE, env=firmware_env(), text=True, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, start_new_session=True,
    ) as process:
        try:
            stdout, stderr = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()
            raise
    return subprocess.CompletedProcess(command, process.returncode, stdout, stderr)


# ----------------------------------------------------------------------------------------
# Parsing the firmware's lines.

def fields(line: str) -> tuple[list[str], dict[str, str]]:
    """Positional words and key=value pairs of one line."""
    words, pairs = [], {}
    for token in line.split():
        if "=" in token:
            key, value = token.split("=", 1)
            pairs[key] = value
        else:
            words.append(token)
    return words, pairs


def vec(text: str) -> list[float]:
    values = [float(x) for x in text.split(",")]
    assert len(values) == 3, text
    return values


def lines_of(output: str, kind: str) -> list[tuple[list[str], dict[str, str]]]:
    return [fields(line) for line in output.splitlines() if line.split(" ", 1)[0] == kind]


# ----------------------------------------------------------------------------------------
# ELF (32-bit little-endian ARM): sections and symbols.

def elf_section_list(path: Path) -> list[tuple[str, dict[str, int]]]:
    """The section headers in index order, with their names."""
    data = path.read_bytes()
    assert data[:4] == b"\x7fELF" and data[4] == 1 and data[5] == 1, f"{path}: not ELF32 LE"
    shoff = struct.unpack_from("<I", data, 0x20)[0]
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    headers = [struct.unpack_from("<10I", data, shoff + i * shentsize) for i in range(shnum)]
    names_off = headers[shstrndx][4]

    def name(offset: int, table: int) -> str:
        end = data.index(b"\0", table + offset)
        return data[table + offset:end].decode()

    return [
        (name(h[0], names_off),
         {"type": h[1], "flags": h[2], "addr": h[3], "offset": h[4], "size": h[5], "link": h[6]})
        for h in headers
    ]


def elf_sections(path: Path) -> dict[str, dict[str, int]]:
    return dict(elf_section_list(path))


def elf_symbols(path: Path) -> list[str]:
    data = path.read_bytes()
    sections = elf_section_list(path)
    symtabs = [h for name, h in sections if h["type"] == 2]  # SHT_SYMTAB
    if not symtabs:
        return []
    symtab = symtabs[0]
    strtab = sections[symtab["link"]][1]
    names = []
    for i in range(symtab["size"] // 16):
        name_off = struct.unpack_from("<I", data, symtab["offset"] + 16 * i)[0]
        start = strtab["offset"] + name_off
        names.append(data[start:data.index(b"\0", start)].decode(errors="replace"))
    return names


ALLOC_SYMBOL = re.compile(
    r"__rust_(alloc|dealloc|realloc|alloc_zeroed|alloc_error_handler|no_alloc_shim)"
    r"|__rg_alloc|__rdl_alloc|_ZN5alloc|Cs\w+_5alloc"
)
PANIC_SYMBOL = re.compile(r"_ZN4core9panicking|rust_begin_unwind|panic_fmt|panic_bounds_check")
# libm's single-precision trigonometry (software double inside): the crate's own kernels and
# range reduction replace it for every f32 angle.
LIBM_TRIG_SYMBOL = re.compile(
    r"_ZN4libm4math\d+(k_sinf|k_cosf|sinf|cosf|sincosf|tanf|rem_pio2f|rem_pio2_large)"
)


def llvm_size() -> str | None:
    """llvm-size from rustup's llvm-tools (what cargo-binutils' rust-size runs) or PATH."""
    try:
        sysroot = subprocess.run(
            ["rustc", "--print", "sysroot"], text=True, capture_output=True, check=True
        ).stdout.strip()
        for candidate in Path(sysroot, "lib", "rustlib").glob("*/bin/llvm-size"):
            return str(candidate)
    except (OSError, subprocess.CalledProcessError):
        pass
    return shutil.which("llvm-size")


# ----------------------------------------------------------------------------------------
# 1. Builds.

def lint(checks: Checks) -> None:
    log("cargo fmt --check, cargo clippy -D warnings (the crate is outside the workspace)")
    fmt = cargo_firmware("fmt", "--check")
    checks.check(fmt.returncode == 0, "the crate is formatted (cargo fmt)", fmt.stdout[-1500:])
    clippy = cargo_firmware("clippy", "--release", "--", "-D", "warnings")
    checks.check(clippy.returncode == 0, "cargo clippy -D warnings", clippy.stderr[-3000:])


def build(checks: Checks) -> None:
    log("the panic check's canary: image-pd with an unwrap must fail to link")
    canary = cargo_firmware("build", "--release", "--bin", "image-pd", "--features", "panic-canary")
    checks.check(
        canary.returncode != 0 and "a_panic_path_is_linked_into_this_image" in canary.stderr,
        "a panic path left in an image fails its link (canary)",
        f"exit {canary.returncode}; stderr tail: {canary.stderr[-600:]}",
    )
    log("cargo build --release --bins (every image)")
    started = time.monotonic()
    built = cargo_firmware("build", "--release", "--bins")
    ok = checks.check(
        built.returncode == 0,
        "every image builds and links; the one-controller images with the panic-never handler",
        built.stderr[-3000:],
    )
    print(f"      build: {time.monotonic() - started:.1f} s")
    if not ok:
        raise SystemExit(finish(checks))


# ----------------------------------------------------------------------------------------
# 2. QEMU runs.

def run_image(name: str) -> subprocess.CompletedProcess[str]:
    # `cargo run` uses the runner of .cargo/config.toml: the one QEMU command line.
    return cargo_firmware("run", "--release", "--quiet", "--bin", name, timeout=QEMU_TIMEOUT_S)


def run_firmware(checks: Checks) -> str:
    outputs = []
    for attempt in (1, 2):
        log(f"QEMU run {attempt} of {FIRMWARE}")
        started = time.monotonic()
        try:
            result = run_image(FIRMWARE)
        except subprocess.TimeoutExpired:
            checks.check(False, f"run {attempt} ends within {QEMU_TIMEOUT_S} s", "timed out")
            raise SystemExit(finish(checks))
        print(f"      run {attempt}: {time.monotonic() - started:.1f} s")
        (WORK / f"firmware-run{attempt}.txt").write_text(result.stdout)
        checks.check(
            result.returncode == 0 and result.stdout.rstrip().endswith("end ok"),
            f"run {attempt} exits 0 and ends `end ok`",
            f"exit {result.returncode}; tail: {result.stdout[-400:]} {result.stderr[-400:]}",
        )
        outputs.append(result.stdout)
    checks.check(
        outputs[0] == outputs[1],
        "the two runs print the same bytes (trajectories, flags, instruction counts)",
        "outputs differ; see target/firmware-check/firmware-run{1,2}.txt",
    )
    for name in IMAGES:
        try:
            result = run_image(name)
            ok, detail = result.returncode == 0, f"exit {result.returncode} {result.stderr[-300:]}"
        except subprocess.TimeoutExpired:
            ok, detail = False, "timed out"
        checks.check(ok, f"{name} runs its steps and exits 0", detail)
    return outputs[0]


# ----------------------------------------------------------------------------------------
# 3a. Calibration.

def check_calibration(checks: Checks, out: str) -> dict:
    (words, head), = lines_of(out, "firmware")
    per_count = int(head["instructions_per_count"])
    checks.check(per_count == 40, "SysTick runs at 25 MHz: 40 instructions per count", str(per_count))
    for _, c in lines_of(out, "calibrate"):
        instructions, counts = int(c["instructions"]), int(c["counts"])
        checks.check(
            abs(counts * per_count - instructions) <= per_count,
            f"QEMU counts instructions: loop {c['loop']} × {c['iterations']}",
            f"{counts} counts × {per_count} against {instructions} instructions",
        )
    (_, dwt), = lines_of(out, "dwt")
    return {"per_count": per_count, "dwt_delta": int(dwt["cyccnt_delta"])}


# ----------------------------------------------------------------------------------------
# 3b. Trajectories against leg-sim.

def leg_sim_binary() -> str:
    given = os.environ.get("LEG_SIM")
    if given:
        return given
    log("cargo build --release -p leg-sim (set LEG_SIM to use a built one)")
    subprocess.run(["cargo", "build", "--release", "-p", "leg-sim"], cwd=REPO, check=True)
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPO, text=True, capture_output=True, check=True,
    )
    return str(Path(json.loads(meta.stdout)["target_directory"], "release", "leg-sim"))


def scenario_text(kind: str, model: str | None, plant: str, manoeuvre) -> str:
    start, target = manoeuvre
    model_line = f'model = "{model}"\n' if model else ""
    return (
        "# Written by examples/firmware/check.py: a run the firmware makes.\n"
        f'duration = 1.0\nplant = "{plant}"\n\n[leg]\npreset = "paper"\n\n'
        f'[controller]\nkind = "{kind}"\n{model_line}\n'
        '[loop]\nrate_hz = 1000.0\nintegrator = "rk4"\nsubsteps = 10\n\n'
        f"[initial]\nsettled = false\nq_deg = {start}\n\n"
        f'[reference]\nkind = "step"\nq_deg = {target}\n'
    )


def read_reference(path: Path) -> dict[int, tuple[list[float], list[float], list[float]]]:
    rows = {}
    with path.open() as f:
        for row in csv.DictReader(f):
            k = round(float(row["t_s"]) * 1000.0)
            q = [math.radians(float(row[f"q{i}_deg"])) for i in (1, 2, 3)]
            qd = [float(row[f"qd{i}_rad_s"]) for i in (1, 2, 3)]
            tau = [float(row[f"tau{i}_nm"]) for i in (1, 2, 3)]
            rows[k] = (q, qd, tau)
    return rows


def check_trajectories(checks: Checks, out: str) -> list[dict]:
    leg_sim = leg_sim_binary()
    headers = {w[1]: p for w, p in lines_of(out, "run")}
    ends = {w[1]: p for w, p in lines_of(out, "run_end")}
    samples: dict[str, list] = {}
    for w, p in lines_of(out, "traj"):
        samples.setdefault(w[1], []).append((int(w[2]), vec(p["q"]), vec(p["qd"]), vec(p["tau"])))
    checks.check(
        sorted(headers) == sorted(RUNS), "the firmware makes the expected closed-loop runs",
        f"{sorted(headers)}",
    )
    results = []
    for name, (kind, model, plant, manoeuvre, file) in RUNS.items():
        head = headers.get(name, {})
        controller = kind if model is None else f"{kind}_{model}"
        start, target = manoeuvre
        checks.check(
            head.get("controller") == controller and head.get("plant") == plant
            and vec(head.get("from_deg", "0,0,0")) == start
            and vec(head.get("to_deg", "0,0,0")) == target,
            f"{name}: {controller}, {plant} plant, {start} → {target} deg",
            str(head),
        )
        if file:
            scenario = REPO / file
        else:
            scenario = WORK / f"{name}.toml"
            scenario.write_text(scenario_text(kind, model, plant, manoeuvre))
        csv_path = WORK / f"{name}.csv"
        subprocess.run(
            [leg_sim, "simulate", str(scenario), "--out", str(csv_path)],
            check=True, capture_output=True,
        )
        reference = read_reference(csv_path)
        ticks, every = int(head["ticks"]), int(head["every"])
        streamed = samples.get(name, [])
        checks.check(
            [s[0] for s in streamed] == list(range(0, ticks + 1, every))
            and sorted(reference) == list(range(ticks + 1)),
            f"{name}: every {every}th of {ticks + 1} samples streamed, leg-sim has all",
            f"{len(streamed)} streamed, {len(reference)} in leg-sim's CSV",
        )
        dq = dqd = dtau = 0.0
        for k, q, qd, tau in streamed:
            rq, rqd, rtau = reference[k]
            dq = max(dq, *(abs(a - b) for a, b in zip(q, rq)))
            dqd = max(dqd, *(abs(a - b) for a, b in zip(qd, rqd)))
            dtau = max(dtau, *(abs(a - b) for a, b in zip(tau, rtau)))
        checks.check(
            dq <= TOLERANCE_RAD,
            f"{name}: f32 on the target within {TOLERANCE_RAD} rad of leg-sim's f64 run",
            f"max |Δq| = {dq:.3e} rad",
        )
        end = ends.get(name, {})
        checks.check(
            end.get("missed_ticks") == "0" and end.get("faults") == "0",
            f"{name}: no tick missed, no fault", str(end),
        )
        results.append({
            "name": name, "controller": controller, "plant": plant, "dq": dq, "dqd": dqd,
            "dtau": dtau, "busy": int(end.get("busy_max_instructions", "0")),
            "period": int(end.get("period_instructions", "0")), "file": file,
        })
        print(f"      {name}: max |Δq| {dq:.2e} rad, |Δq̇| {dqd:.2e} rad/s, |Δτ| {dtau:.2e} N m")
    return results


# ----------------------------------------------------------------------------------------
# 3c. Faults.

# The fault each injected case must raise, by the guard's rules (control/mod.rs): a
# non-finite measured state, then a non-finite reference; NonFiniteTorque where the law's
# own arithmetic overflows f32 (max 3.4e38) on finite input.
NON_FINITE_TORQUE = {
    "state_q_3e38": set(CONTROLLERS),  # K_p (q_d − q) with q = 3e38
    "state_qd_1e20": {"computed_torque_full"},  # C(q, q̇) q̇ has q̇² = 1e40
    "ref_qd_1e20": {"feedforward_full"},  # ID(q_d, q̇_d, …) has q̇_d² = 1e40
}


def finite(v: list[float]) -> bool:
    return all(math.isfinite(x) for x in v)


def check_faults(checks: Checks, out: str) -> dict:
    (_, leg), = lines_of(out, "fault_leg")
    limit = vec(leg["torque_limit"])
    lower, upper = [-math.pi] * 3, [math.pi] * 3  # the paper's joint limits
    cases = {w[1]: {k: vec(v) for k, v in p.items()} for w, p in lines_of(out, "case")}
    damping = {w[1]: vec(p["damping"]) for w, p in lines_of(out, "controller")}
    seen = 0
    wrong = []
    for w, p in lines_of(out, "fault"):
        controller, case = w[1], w[2]
        c = cases[case]
        tau = vec(p["tau"])
        fault, saturated, clamped = p["fault"], p["saturated"] == "1", p["clamped"] == "1"
        if not (finite(c["q"]) and finite(c["qd"])):
            expected = "NonFiniteState"
        elif not (finite(c["ref_q"]) and finite(c["ref_qd"]) and finite(c["ref_qdd"])):
            expected = "NonFiniteReference"
        elif controller in NON_FINITE_TORQUE.get(case, ()):
            expected = "NonFiniteTorque"
        else:
            expected = "none"
        problems = []
        if fault != expected:
            problems.append(f"fault {fault}, expected {expected}")
        if not (finite(tau) and all(abs(t) <= l for t, l in zip(tau, limit))):
            problems.append(f"torque {tau} not finite within ±{limit}")
        if expected == "none":
            beyond = any(not lo <= x <= hi for x, lo, hi in zip(c["ref_q"], lower, upper))
            at_limit = any(abs(t) == l for t, l in zip(tau, limit))
            if clamped != beyond:
                problems.append(f"clamped={clamped} for a reference {'beyond' if beyond else 'within'} the limits")
            if saturated != at_limit:
                problems.append(f"saturated={saturated} with torque {tau}")
            if case == "saturating" and not saturated:
                problems.append("a 1 rad error on every joint did not saturate")
        else:
            # The fallback: −b ⊙ q̇ within ±τ_max if q̇ is finite, else zero; no flags.
            b = damping[controller]
            if finite(c["qd"]):
                want = [max(-l, min(l, -bi * v)) for bi, v, l in zip(b, c["qd"], limit)]
            else:
                want = [0.0, 0.0, 0.0]
            if any(abs(t - x) > 1e-6 * max(1.0, abs(x)) for t, x in zip(tau, want)):
                problems.append(f"fallback torque {tau}, expected {want}")
            if saturated or clamped:
                problems.append("a fallback reports saturated or clamped")
        seen += 1
        if problems:
            wrong.append(f"{controller}/{case}: {'; '.join(problems)}")
    checks.check(
        seen == len(CONTROLLERS) * len(cases) and len(cases) >= 15,
        f"every controller answers every injected case ({seen})",
        f"{seen} answers, {len(cases)} cases",
    )
    checks.check(
        not wrong,
        "faults: the right Fault, finite torque within τ_max, the fallback, the flags",
        " | ".join(wrong[:6]),
    )
    return {"cases": len(cases), "answers": seen, "limit": limit}


# ----------------------------------------------------------------------------------------
# 3d. Instruction counts.

def check_counts(checks: Checks, out: str) -> dict:
    counts = {w[1]: p for w, p in lines_of(out, "count")}
    (_, method), = lines_of(out, "count_method")
    missing = [op for op, _ in OPERATIONS if op not in counts]
    checks.check(not missing, "an instruction count for every operation and controller", str(missing))
    table = {}
    for op, _ in OPERATIONS:
        p = counts.get(op)
        if p is None:
            continue
        nominal = float(p["nominal_mean"])
        row = {
            "nominal": nominal,
            "min": int(p["nominal_min"]),
            "max": int(p["nominal_max"]),
            "stack": int(p["stack_bytes"]),
            "injected": {k: int(p[k]) for k in NON_FINITE_INJECTIONS + RANGE_INJECTIONS},
        }
        table[op] = row
    sane = all(0 < r["min"] <= r["nominal"] <= r["max"] < 100_000 for r in table.values())
    checks.check(sane, "counts are positive and ordered (min ≤ mean ≤ max)", "")
    # The counts are deterministic, so the bound is a check, not a measurement to eyeball.
    over = {op: f"{max(r['injected'].values())} against {r['max']}" for op, r in table.items()
            if max(r["injected"].values()) > TARGET_WORST_RATIO * r["max"]}
    checks.check(not over, f"no injected input costs more than {TARGET_WORST_RATIO:g}× nominal, "
                 "for every operation and controller", str(over))
    # The targets, deterministic like every count, so a regression fails the check.
    over_target = {op: f"{table[op]['max']} against {limit}" for op, limit in TARGET_INSTRUCTIONS.items()
                   if op in table and table[op]["max"] > limit}
    checks.check(not over_target, "the instruction targets: " + ", ".join(
        f"{op} ≤ {limit}" for op, limit in TARGET_INSTRUCTIONS.items()), str(over_target))
    (_, stack), = lines_of(out, "stack")
    (_, objects), = lines_of(out, "sizes")
    return {
        "objects": {k: int(v) for k, v in objects.items()},
        "ops": table, "reps": int(method["reps"]), "states": int(method["states"]),
        "high_water": int(stack["high_water_bytes"]), "stack_size": int(stack["size_bytes"]),
    }


# ----------------------------------------------------------------------------------------
# 3e. Images: sections, no allocator, no panic machinery.

def check_images(checks: Checks) -> dict:
    sizes = {}
    tool = llvm_size()
    for name in [FIRMWARE] + IMAGES:
        path = ELF_DIR / name
        sections = elf_sections(path)
        sizes[name] = {s: sections.get(s, {"size": 0})["size"]
                       for s in (".vector_table", ".text", ".rodata", ".data", ".bss", ".uninit")}
        symbols = elf_symbols(path)
        allocs = sorted({s for s in symbols if ALLOC_SYMBOL.search(s)})
        checks.check(not allocs and symbols, f"{name}: no allocator or alloc code linked", str(allocs[:5]))
        trig = sorted({s for s in symbols if LIBM_TRIG_SYMBOL.search(s)})
        checks.check(not trig and symbols, f"{name}: no libm trigonometry linked", str(trig[:5]))
        if name != FIRMWARE:
            panics = sorted({s for s in symbols if PANIC_SYMBOL.search(s)})
            checks.check(not panics, f"{name}: no panic machinery in the symbol table", str(panics[:5]))
        if tool:
            listed = subprocess.run([tool, "-A", str(path)], text=True, capture_output=True).stdout
            theirs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\.\w+)\s+(\d+)", listed, re.M)}
            checks.check(
                all(theirs.get(s, 0) == n for s, n in sizes[name].items()),
                f"{name}: the ELF parser agrees with llvm-size", f"{theirs} against {sizes[name]}",
            )
    ct = sizes["image-computed-torque"][".text"]
    checks.check(ct <= TARGET_CT_TEXT_BYTES,
                 f"image-computed-torque: .text within {TARGET_CT_TEXT_BYTES} bytes", f"{ct} bytes")
    return sizes


# ----------------------------------------------------------------------------------------
# 4. Report.

def fmt_count(row: dict) -> str:
    if row["min"] == row["max"]:
        return f"{row['min']}"
    return f"{row['nominal']:.1f} ({row['min']}–{row['max']})"


def report(calibration, runs, faults, counts, sizes, elapsed) -> str:
    ops = counts["ops"]
    out = []
    out.append(
        f"Instructions per call (f32, opt-level 3, fat LTO; {counts['states']} varied states, "
        f"{counts['reps']} calls each; every state gave the same count unless a range is "
        "shown). Worst cases: the highest count over the injected inputs, as a ratio to "
        f"nominal. µs at {ESTIMATE_MHZ} MHz: **an estimate**, instructions ÷ {ESTIMATE_MHZ} "
        "(one cycle per instruction, see below).\n"
    )
    out.append("| operation | instructions | worst NaN/±inf | ratio | worst beyond range | ratio "
               f"| µs at {ESTIMATE_MHZ} MHz (est.) | stack (bytes) | target | met? |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---|---|")
    for op, label in OPERATIONS:
        row = ops.get(op)
        if row is None:
            continue
        inj = row["injected"]
        nf = max(NON_FINITE_INJECTIONS, key=lambda k: inj[k])
        rg = max(RANGE_INJECTIONS, key=lambda k: inj[k])
        ratio_nf, ratio_rg = inj[nf] / row["nominal"], inj[rg] / row["nominal"]
        target = TARGET_INSTRUCTIONS.get(op)
        if target is not None:
            met = "yes" if row["max"] <= target else f"no ({row['max'] / target:.2f}×)"
            worst = max(ratio_nf, ratio_rg)
            met += "; worst case " + ("yes" if worst <= TARGET_WORST_RATIO else "no")
            target_text = f"≤ {target}, worst ≤ {TARGET_WORST_RATIO:g}×"
        else:
            met, target_text = "", ""
        if op == "call_overhead":
            out.append(f"| {label} | {fmt_count(row)} | | | | | | {row['stack']} | | |")
            continue
        out.append(
            f"| {label} | {fmt_count(row)} | {inj[nf]} (`{nf}`) | {ratio_nf:.1f}× "
            f"| {inj[rg]} (`{rg}`) | {ratio_rg:.1f}× | {row['nominal'] / ESTIMATE_MHZ:.2f} "
            f"| {row['stack']} | {target_text} | {met} |"
        )
    out.append("")
    out.append("| image | `.vector_table` | `.text` | `.rodata` | `.data` | `.bss` | `.text` beyond `image-none` |")
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    base = sizes["image-none"][".text"]
    for name in IMAGES + [FIRMWARE]:
        s = sizes[name]
        extra = "" if name in ("image-none", FIRMWARE) else f"{s['.text'] - base}"
        out.append(
            f"| `{name}` | {s['.vector_table']} | {s['.text']} | {s['.rodata']} | {s['.data']} "
            f"| {s['.bss'] + s['.uninit']} | {extra} |"
        )
    ct = sizes["image-computed-torque"][".text"]
    out.append("")
    out.append(
        f"ComputedTorque image `.text` {ct} bytes against the target ≤ {TARGET_CT_TEXT_BYTES}: "
        + ("met." if ct <= TARGET_CT_TEXT_BYTES else f"not met ({ct / TARGET_CT_TEXT_BYTES:.2f}×).")
    )
    out.append("")
    out.append("| closed-loop run | controller | plant | max \\|Δq\\| (rad) | max \\|Δq̇\\| (rad/s) "
               "| max \\|Δτ\\| (N m) | busiest tick (instructions) |")
    out.append("|---|---|---|---:|---:|---:|---:|")
    for r in runs:
        out.append(
            f"| `{r['name']}` | {r['controller']} | {r['plant']} | {r['dq']:.1e} | {r['dqd']:.1e} "
            f"| {r['dtau']:.1e} | {r['busy']} of {r['period']} |"
        )
    out.append("")
    out.append(
        f"Stack high-water mark of the firmware image: {counts['high_water']} bytes of "
        f"{counts['stack_size']}. DWT CYCCNT advanced by {calibration['dwt_delta']} over "
        "20 000 instructions" + (" (not modelled by QEMU)." if calibration["dwt_delta"] == 0 else ".")
    )
    objects = counts["objects"]
    out.append(
        "Bytes of RAM per object (`size_of`): "
        + ", ".join(f"`{k}` {v}" for k, v in objects.items()) + "."
    )
    out.append(f"Faults: {faults['answers']} answers ({faults['cases']} cases × 7 controllers) checked.")
    out.append(f"Check time: {elapsed:.0f} s.")
    return "\n".join(out) + "\n"


def finish(checks: Checks) -> int:
    failed = len(checks.failures)
    print(f"\nfirmware: {checks.passed} passed, {failed} failed")
    for f in checks.failures:
        print(f"  FAIL {f}")
    return 1 if failed else 0


def main() -> int:
    started = time.monotonic()
    WORK.mkdir(parents=True, exist_ok=True)
    checks = Checks()
    lint(checks)
    build(checks)
    out = run_firmware(checks)
    calibration = check_calibration(checks, out)
    runs = check_trajectories(checks, out)
    faults = check_faults(checks, out)
    counts = check_counts(checks, out)
    sizes = check_images(checks)
    elapsed = time.monotonic() - started
    REPORT.write_text(report(calibration, runs, faults, counts, sizes, elapsed))
    print(f"      report: {REPORT.relative_to(REPO)} ({elapsed:.0f} s)")
    return finish(checks)


if __name__ == "__main__":
    sys.exit(main())
