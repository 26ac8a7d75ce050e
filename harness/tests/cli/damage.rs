//! Damage laws through `bigend run` (`model.damage`, `[damage]`): the maps
//! and figures a cycle run writes, the fretting wear of an imported history,
//! and the one-line errors of bad damage input.

use super::bad_input::check_error;
use super::{BASE, GT_SURFACE, TempDir, bigend_to, num, run_text};

/// The valid cycle case of `cycle_input` and its pressure curve.
const CYCLE: &str = include_str!("../data/cycle-case.toml");
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// `CYCLE` on 4° steps (at most 3 cycles) with `extra` after `[model]`'s cavitation line.
fn cycle_with(model: &str, tables: &str) -> String {
    CYCLE
        .replacen("step_deg = 1.0", "step_deg = 4.0\nmax_cycles = 3", 1)
        .replacen(
            "cavitation = \"complementarity\"",
            &format!("cavitation = \"complementarity\"\n{model}"),
            1,
        )
        + tables
}

/// Runs `text` (with the pressure curve and the files `extra` beside it) in
/// a temp folder; returns the output folder and the process output.
fn run(label: &str, text: &str, extra: &[(&str, &str)]) -> (TempDir, std::process::Output) {
    let dir = TempDir::new(label);
    let file = dir.write(&format!("{label}.toml"), text);
    dir.write("cycle-pressure.csv", PRESSURE);
    for (name, body) in extra {
        dir.write(name, body);
    }
    let out = bigend_to(
        &["run", &file.display().to_string()],
        &dir.path().join("out"),
    );
    (dir, out)
}

fn rejects(label: &str, text: &str, extra: &[(&str, &str)], key: &str, what: &str) {
    let (dir, out) = run(label, text, extra);
    let file = dir
        .path()
        .join(format!("{label}.toml"))
        .display()
        .to_string();
    check_error(&out, &file, key, what);
}

#[test]
fn cycle_with_both_laws_writes_maps_and_figures() {
    let text = cycle_with(
        "asperity = \"greenwood-tripp\"\ndamage = [\"cdi\", \"archard\"]",
        &format!("\n{GT_SURFACE}[damage]\nwear_coefficient = 1e-17\n"),
    );
    let (dir, out) = run("damage-both", &text, &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("cavitation damage index (max)"), "{stdout}");
    assert!(
        stdout.contains("wrote ") && stdout.contains("damage.csv"),
        "{stdout}"
    );
    let out_dir = dir.path().join("out");
    let maps = std::fs::read_to_string(out_dir.join("damage.csv")).expect("damage.csv");
    let mut lines = maps.lines();
    assert_eq!(
        lines.next(),
        Some("theta_deg,z_m,shell,cdi_m3_per_s,cdi_normalised,collapse_events,wear_m")
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    assert_eq!(rows.len(), 48 * 9, "one row per node");
    let col = |i: usize| -> Vec<f64> { rows.iter().map(|r| r[i].parse().unwrap()).collect() };
    let (cdi, normalised, events) = (col(3), col(4), col(5));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["damage"], serde_json::json!(["cdi", "archard"]));
    // The figures are those of the map.
    let max = cdi.iter().copied().fold(0.0, f64::max);
    assert!(max > 0.0, "the whirling film cavitates and reforms");
    // serde_json reads floats to within an ulp (no `float_roundtrip`).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
    // The reported node: the first whose index ties with the largest
    // (within 1e-9 relative, the map is symmetric about the mid-plane).
    let (angle, z) = (
        num(&summary["cdi_max_angle_deg"]),
        num(&summary["cdi_max_z_m"]),
    );
    let top = rows
        .iter()
        .position(|r| close(r[0].parse().unwrap(), angle) && close(r[1].parse().unwrap(), z))
        .expect("the reported node is a node");
    assert!(cdi[top] >= max * (1.0 - 1e-9), "{} vs {max}", cdi[top]);
    assert!(close(num(&summary["cdi_max"]), cdi[top]));
    assert!(
        cdi[..top].iter().all(|&v| v < max * (1.0 - 1e-9)),
        "the first such node"
    );
    assert_eq!(summary["cdi_max_shell"], rows[top][2].as_str());
    assert!(normalised[top] >= 1.0 - 1e-9);
    assert!(normalised.iter().all(|&v| (0.0..=1.0).contains(&v)));
    assert_eq!(
        num(&summary["collapse_events"]),
        events.iter().sum::<f64>(),
        "event count"
    );
    // Every node with damage had an event, and back.
    assert!(
        cdi.iter()
            .zip(&events)
            .all(|(&c, &e)| (c > 0.0) == (e > 0.0))
    );
    for shell in ["rod", "cap"] {
        let peak = &summary[format!("cdi_{shell}_shell")];
        if !peak.is_null() {
            assert_eq!(peak["shell"], shell);
        }
    }
    let wear = col(6);
    assert!(close(
        num(&summary["wear_max_m"]),
        wear.iter().copied().fold(0.0, f64::max)
    ));
    assert!(wear.iter().all(|&w| w >= 0.0 && w.is_finite()));
}

/// `cycle.wear_update`: the last cycle's wear times `cycles_per_update`
/// deepens the bore, twice; the worn depth is the sum of the two stages'
/// wear, so it is at least one cycle's wear times the factor.
#[test]
fn wear_update_deepens_the_bore() {
    let text = cycle_with(
        "asperity = \"greenwood-tripp\"\ndamage = \"archard\"",
        &format!("\n{GT_SURFACE}[damage]\nwear_coefficient = 1e-17\n"),
    )
    .replacen(
        "max_cycles = 3",
        "max_cycles = 3\nwear_update = { updates = 2, cycles_per_update = 1e3 }",
        1,
    );
    let (dir, out) = run("wear-update", &text, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out_dir = dir.path().join("out");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(num(&summary["wear_updates"]), 2.0);
    let (worn, wear) = (num(&summary["worn_max_m"]), num(&summary["wear_max_m"]));
    assert!(wear > 0.0, "contact wears the bore");
    assert!(
        worn >= 1e3 * wear * 0.5 && worn.is_finite(),
        "{worn} vs {wear}"
    );
    let maps = std::fs::read_to_string(out_dir.join("damage.csv")).unwrap();
    assert!(maps.lines().next().unwrap().ends_with(",wear_m,worn_m"));
    assert!(
        num(&summary["cycles_run"]) >= 6.0,
        "three stages of at least two cycles"
    );
}

#[test]
fn runs_without_damage_write_no_damage_output() {
    let (dir, out) = run("damage-none", &cycle_with("", ""), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out_dir = dir.path().join("out");
    assert!(!out_dir.join("damage.csv").exists());
    let summary = std::fs::read_to_string(out_dir.join("summary.json")).unwrap();
    assert!(
        !summary.contains("cdi_max") && !summary.contains("\"damage\""),
        "{summary}"
    );
}

/// Seed 001's fretting sum on a steady case: two nodes, two steps, by hand in
/// mm²/N × MPa × mm = mm.
#[test]
fn fretting_history_gives_the_hand_sum() {
    let history = "node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m\n\
                   7,10,0.0,0,0,40e6,0.001e-3\n7,10,0.0,1,360,80e6,0.0025e-3\n\
                   8,200,0.004,0,0,5e6,0.01e-3\n8,200,0.004,1,360,0,0.02e-3\n";
    let text = format!("{BASE}\n[damage]\nfretting_history = \"shell-back.csv\"\n");
    let (dir, summary) = run_text("fretting", &text, &[("shell-back.csv", history)]);
    let out_dir = dir.path().join("out");
    // Node 7: 4.637e-12 × (40 × 0.001 + 80 × 0.0025) mm = 1.11288e-12 mm.
    let node7_mm = 4.637e-12 * (40.0 * 0.001 + 80.0 * 0.0025);
    let wear = num(&summary["fretting_wear_max_m"]);
    assert!((wear - node7_mm * 1e-3).abs() <= 1e-12 * wear, "{wear}");
    assert_eq!(num(&summary["fretting_max_node"]), 7.0);
    assert_eq!(num(&summary["fretting_max_angle_deg"]), 10.0);
    assert_eq!(num(&summary["fretting_max_slip_m"]), 0.02e-3);
    assert_eq!(num(&summary["fretting_steps"]), 2.0);
    let table = std::fs::read_to_string(out_dir.join("fretting.csv")).unwrap();
    assert!(
        table.starts_with("node,theta_deg,z_m,wear_m,max_slip_m,steps\n"),
        "{table}"
    );
    assert_eq!(table.lines().count(), 3);
}

#[test]
fn bad_damage_input_names_the_key() {
    rejects(
        "damage-unknown",
        &cycle_with("damage = [\"cdi\", \"erosion\"]", ""),
        &[],
        "model.damage",
        "unknown damage law \"erosion\" (choose from cdi, archard",
    );
    rejects(
        "damage-twice",
        &cycle_with("damage = [\"cdi\", \"cdi\"]", ""),
        &[],
        "model.damage",
        "listed twice",
    );
    rejects(
        "damage-type",
        &cycle_with("damage = 3", ""),
        &[],
        "model.damage",
        "a damage law name or a list of names",
    );
    rejects(
        "damage-steady",
        &BASE.replacen(
            "cavitation = \"complementarity\"",
            "cavitation = \"complementarity\"\ndamage = \"cdi\"",
            1,
        ),
        &[],
        "model.damage",
        "a steady case has none",
    );
    rejects(
        "damage-archard-smooth",
        &cycle_with("damage = \"archard\"", ""),
        &[],
        "model.damage",
        "needs model.asperity",
    );
    rejects(
        "damage-wear-without-archard",
        &cycle_with("damage = \"cdi\"", "[damage]\nwear_coefficient = 1e-17\n"),
        &[],
        "damage.wear_coefficient",
        "only applies with \"archard\"",
    );
    rejects(
        "damage-threshold",
        &cycle_with("damage = \"cdi\"", "[damage]\nvapour_threshold = 1.5\n"),
        &[],
        "damage.vapour_threshold",
        "must be below 1",
    );
    rejects(
        "damage-negative-k",
        &cycle_with(
            "asperity = \"greenwood-tripp\"\ndamage = \"archard\"",
            &format!("\n{GT_SURFACE}[damage]\nwear_coefficient = -1.0\n"),
        ),
        &[],
        "damage.wear_coefficient",
        "must be non-negative",
    );
    rejects(
        "damage-unknown-key",
        &cycle_with("", "[damage]\nwear = 1.0\n"),
        &[],
        "damage.wear",
        "unknown key (expected one of `wear_coefficient`",
    );
    rejects(
        "wear-update-without-archard",
        &cycle_with("damage = \"cdi\"", "").replacen(
            "max_cycles = 3",
            "max_cycles = 3\nwear_update = { updates = 1, cycles_per_update = 10.0 }",
            1,
        ),
        &[],
        "cycle.wear_update",
        "needs \"archard\" in model.damage",
    );
    rejects(
        "wear-update-zero",
        &cycle_with(
            "asperity = \"greenwood-tripp\"\ndamage = \"archard\"",
            &format!("\n{GT_SURFACE}"),
        )
        .replacen(
            "max_cycles = 3",
            "max_cycles = 3\nwear_update = { updates = 0, cycles_per_update = 10.0 }",
            1,
        ),
        &[],
        "cycle.wear_update.updates",
        "must be at least 1",
    );
    rejects(
        "fretting-coefficient-alone",
        &cycle_with("", "[damage]\nfretting_coefficient = 1e-18\n"),
        &[],
        "damage.fretting_coefficient",
        "only applies with damage.fretting_history",
    );
    rejects(
        "fretting-bad-line",
        &cycle_with("", "[damage]\nfretting_history = \"h.csv\"\n"),
        &[(
            "h.csv",
            "node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m\n1,0,0,0,0,-5,0\n",
        )],
        "damage.fretting_history",
        "h.csv line 2: contact_pressure_pa must be non-negative",
    );
    rejects(
        "fretting-missing",
        &cycle_with("", "[damage]\nfretting_history = \"none.csv\"\n"),
        &[],
        "damage.fretting_history",
        "cannot read the file",
    );
}
