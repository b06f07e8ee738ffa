//! Any text as a scenario file: it is refused with a one-line error naming its key, or it
//! is a scenario whose run (when cheap enough to fuzz) never records a non-finite value.
#![no_main]

use std::path::Path;

use leg_sim::scenario::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = match Scenario::from_toml(text, Path::new("/nonexistent")) {
        Ok(s) => s,
        Err(e) => {
            let line = e.to_string();
            assert_eq!(line.lines().count(), 1, "{line}");
            return;
        }
    };
    // The library bounds every run; the fuzzer runs only the cheap ones, to keep going.
    let steps = scenario.ticks as f64 * f64::from(scenario.config.steps_per_tick());
    let settling = 30.0 * scenario.config.rate * f64::from(scenario.config.steps_per_tick());
    if steps > 2e4 || (scenario.initial.is_none() && settling > 2e5) {
        return;
    }
    if let Ok(run) = scenario.run() {
        for v in run.q.iter().chain(&run.qd).chain(&run.tau) {
            assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
        }
        assert!(run.t.iter().all(|t| t.is_finite()));
    }
});
