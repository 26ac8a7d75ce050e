//! The seed 000 damage trends on the hp fixtures (issue 10), at test-suite
//! cost: each fixture on a 48 × 12 grid (the fixtures' 96 × 24 halved) with
//! its eye rigid (the `[elastic]` table dropped: an elastic cycle costs
//! 5–6× a rigid one), otherwise as written (with its `model.damage`). The
//! full fixtures' figures are in the issue note.
//!
//! * The CDI maximum grows with engine speed over 8500 → 10500 → 11500 →
//!   12500 rpm (measured on this grid at 1°: 1.76, 2.95, 3.58, 4.22 µm³/µs,
//!   i.e. ×2.4 over the range).
//! * Under crank-angle refinement on `hp-steel-8500` (1°, 0.5°, 0.25°)
//!   the maximum changes by at most 10 % between the two finest steps
//!   (measured: −6.7 %, then +4.2 %). The index sums collapse rates
//!   `V_before/Δt`; it converges only where the collapses are resolved in
//!   time. At 12500 rpm they are not (the journal crosses the clearance
//!   within one step when the load reverses at firing TDC, at every step
//!   tried, so those events grow as `1/Δt`: +73 % from 1° to 0.5°), so the
//!   refinement check is made where the model converges on this grid. On
//!   the full fixture (96 × 24, elastic eye) the maximum at 8500 rpm moves
//!   −0.7 % from 1° to 0.5° but +20 % from 0.5° to 0.25°, and the maps
//!   differ node by node by about 47 % (L2) between any two steps (events
//!   shift between neighbouring nodes): the issue note has the study.
//!
//! Not asserted, because the model does not predict it (see the note):
//! seed 000's maxima in the crush reliefs near 90° and 270°. Here the
//! maximum sits on the rod shell crown (300°…60°), where the cavity left by
//! the inertia load collapses as the gas load presses the journal back; the
//! crush reliefs reach 5–50 % of it.

use super::{fixture, num, run_text};

/// Fixture `name` on a 48 × 12 grid, eye rigid, at `step_deg`.
fn coarse(name: &str, step_deg: f64) -> String {
    let text = std::fs::read_to_string(fixture(&format!("{name}.toml"))).unwrap();
    let text = text.split("\n[elastic]").next().unwrap().to_owned();
    for key in [
        "circumferential = 96",
        "axial = 24",
        "step_deg = 1.0",
        "damage = [\"cdi\"",
    ] {
        assert!(text.contains(key), "{name} has no {key}");
    }
    text.replacen("circumferential = 96", "circumferential = 48", 1)
        .replacen("axial = 24", "axial = 12", 1)
        .replacen("step_deg = 1.0", &format!("step_deg = {step_deg}"), 1)
}

/// Runs `text` with the fixtures' pressure curve beside it; its `summary.json`.
fn summary(label: &str, text: &str) -> serde_json::Value {
    let pressure = std::fs::read_to_string(fixture("hp-full-load-pressure.csv")).unwrap();
    run_text(label, text, &[("hp-full-load-pressure.csv", &pressure)]).1
}

#[test]
fn cdi_maximum_grows_with_engine_speed() {
    let mut last = 0.0;
    for rpm in [8500, 10500, 11500, 12500] {
        let name = format!("hp-steel-{rpm}");
        let s = summary(&format!("trend-{rpm}"), &coarse(&name, 1.0));
        let max = num(&s["cdi_max"]);
        eprintln!(
            "{rpm} rpm: CDI max {max:.4e} m³/s at {:.1}°, z = {:.2} mm ({} shell)",
            num(&s["cdi_max_angle_deg"]),
            num(&s["cdi_max_z_m"]) * 1e3,
            s["cdi_max_shell"]
        );
        assert!(max > last, "{rpm} rpm: CDI max {max:e} not above {last:e}");
        last = max;
    }
}

#[test]
fn cdi_maximum_converges_under_crank_angle_refinement_at_8500_rpm() {
    let maxima: Vec<f64> = [1.0, 0.5, 0.25]
        .iter()
        .map(|&step| {
            let s = summary(&format!("refine-{step}"), &coarse("hp-steel-8500", step));
            num(&s["cdi_max"])
        })
        .collect();
    eprintln!("CDI max at 1°, 0.5°, 0.25°: {maxima:?}");
    let change = (maxima[1] - maxima[2]).abs() / maxima[2];
    assert!(change <= 0.10, "0.5° → 0.25°: {:.1} %", change * 100.0);
}
