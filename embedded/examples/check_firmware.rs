//! Checks the figures the firmware printed (`firmware/`, run on QEMU's
//! `mps2-an386`) against the host: the harness's f64 run of the coarse
//! fixture (what `bigend run` computes) within
//! [`agreement::F64_RELATIVE`], and the embedded crate's f32 run on the
//! host within [`agreement::F32_RELATIVE`]; crank angles equal
//! (`bigend_embedded::agreement`). Prints the three runs side by side and
//! the firmware's instructions per step as step time at 180 MHz against
//! the real-time budget.
//!
//! Usage: `cargo run --release -p bigend-embedded --example check_firmware -- LOG`,
//! `LOG` the firmware's output (`key=value` lines). Exits 1 when a figure
//! disagrees or the log lacks one (or reports a failed cycle), 2 on a usage
//! or read error.

use std::collections::HashMap;
use std::process::ExitCode;

use bigend_embedded::agreement::{self, F32_RELATIVE, F64_RELATIVE};
use bigend_embedded::case;
use bigend_embedded::cycle::Figures;

#[path = "../tests/common/mod.rs"]
mod common;

/// Clock of the Cortex-M4F the step time is quoted for, Hz.
const CLOCK_HZ: f64 = 180e6;

/// One figure of a run.
type Figure = fn(&Figures<f64>) -> f64;

/// The `key=value` lines of the firmware's log.
fn parse(log: &str) -> HashMap<&str, &str> {
    log.lines()
        .filter_map(|l| l.trim().split_once('='))
        .collect()
}

/// The figures of the log, or the first key missing or unreadable.
fn figures(keys: &HashMap<&str, &str>) -> Result<Figures<f64>, String> {
    // The firmware prints each f32 in its shortest round-trip form: read
    // back as f32, it is the target's value exactly.
    let get = |k: &str| -> Result<f64, String> {
        keys.get(k)
            .ok_or_else(|| format!("the log has no {k}"))?
            .parse::<f32>()
            .map(f64::from)
            .map_err(|e| format!("{k}: {e}"))
    };
    Ok(Figures {
        moft: get("moft_m")?,
        moft_crank_deg: get("moft_crank_deg")?,
        pofp: get("pofp_pa")?,
        pofp_crank_deg: get("pofp_crank_deg")?,
        max_eccentricity_ratio: get("max_eccentricity_ratio")?,
        max_asperity_pressure: get("max_asperity_pressure_pa")?,
        newton_iterations: get("newton_iterations")? as u32,
        step_halvings: get("step_halvings")? as u32,
    })
}

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: check_firmware LOG");
        return ExitCode::from(2);
    };
    let log = match std::fs::read_to_string(&path) {
        Ok(log) => log,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let keys = parse(&log);
    if let Some(error) = keys.get("error") {
        eprintln!("firmware: {error}");
        return ExitCode::FAILURE;
    }
    let target = match figures(&keys) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let host64 = common::harness_run();
    let host32 = common::embedded_run::<f32>().to_f64();
    println!(
        "{:<26} {:>16} {:>16} {:>16}",
        "figure", "target f32", "host f32", "host f64"
    );
    let rows: [(&str, Figure); 8] = [
        ("moft_m", |f| f.moft),
        ("moft_crank_deg", |f| f.moft_crank_deg),
        ("pofp_pa", |f| f.pofp),
        ("pofp_crank_deg", |f| f.pofp_crank_deg),
        ("max_eccentricity_ratio", |f| f.max_eccentricity_ratio),
        ("max_asperity_pressure_pa", |f| f.max_asperity_pressure),
        ("newton_iterations", |f| f64::from(f.newton_iterations)),
        ("step_halvings", |f| f64::from(f.step_halvings)),
    ];
    for (name, value) in rows {
        println!(
            "{name:<26} {:>16.9e} {:>16.9e} {:>16.9e}",
            value(&target),
            value(&host32),
            value(&host64)
        );
    }
    let budget = case::STEP_DEG / (case::SPEED_RPM * 6.0);
    for key in ["step_instructions_mean", "step_instructions_max"] {
        if let Some(n) = keys.get(key).and_then(|v| v.parse::<f64>().ok()) {
            let t = n / CLOCK_HZ;
            println!(
                "{key}: {n:.4e} = {:.3} ms at 180 MHz (one instruction per cycle), {:.0}x the {:.1} µs of a 2° step at 12 500 rpm",
                t * 1e3,
                t / budget,
                budget * 1e6
            );
        }
    }
    let mut ok = true;
    for (name, reference, relative) in [
        ("host f64", &host64, F64_RELATIVE),
        ("host f32", &host32, F32_RELATIVE),
    ] {
        match agreement::check(&target, reference, relative) {
            Ok(()) => println!("target agrees with {name} (relative {relative:e}, angles equal)"),
            Err(d) => {
                ok = false;
                println!(
                    "target DISAGREES with {name}: {} = {:e}, reference {:e} (relative {relative:e})",
                    d.figure, d.value, d.reference
                );
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
