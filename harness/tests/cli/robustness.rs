//! Robustness of long runs (issue 12): a cycle that fails at a known step
//! and one interrupted by a signal both leave complete, marked partial
//! results; the same case gives the same numbers bitwise on repeated runs,
//! under `sweep --jobs 1` and `--jobs 2` and under `compare`; memory and
//! input size limits refuse a run before it starts.

use core::time::Duration;
use std::path::Path;
use std::time::Instant;

use serde_json::Value;

use super::TempDir;
use super::bad_input::check_error;
use super::{bigend, bigend_to};

/// The coarse cycle case of `cycle_input.rs` (48 × 9 nodes, a 1000 kPa-class
/// pressure curve beside it).
const CYCLE: &str = include_str!("../data/cycle-case.toml");
/// Its pressure curve.
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// `CYCLE` with `[cycle]` `step_deg` replaced by `cycle` (more `[cycle]` keys may follow).
fn cycle_case(cycle: &str) -> String {
    CYCLE.replacen("step_deg = 1.0", cycle, 1)
}

/// The file names in `dir` that are hidden temporaries of an atomic write.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The time series rows (without the header) of `dir/timeseries.csv`.
fn rows(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    text.lines().skip(1).map(str::to_owned).collect()
}

/// The crank angle of a time-series row.
fn crank(row: &str) -> f64 {
    row.split(',').next().unwrap().parse().unwrap()
}

/// Checks the outputs of a run stopped with `status` at `crank_deg` (the
/// end of the failed step, or of the last committed one) in cycle `cycle`
/// after `steps` committed steps of `step_deg`: the time series up to the
/// last committed step, complete maps, a marked summary whose figures come
/// from those steps, the plots, and no temporary file.
fn check_partial(dir: &Path, status: &str, crank_deg: f64, cycle: u64, steps: usize) {
    let s = summary(dir);
    assert_eq!(s["status"], status, "{s}");
    assert_eq!(s["stopped_at_crank_deg"].as_f64(), Some(crank_deg));
    assert_eq!(s["stopped_in_cycle"].as_u64(), Some(cycle));
    assert_eq!(s["steps_completed"].as_u64(), Some(steps as u64));
    let series = rows(dir);
    assert_eq!(series.len(), steps);
    let last = series.last().map(|r| crank(r));
    let min_film = series
        .iter()
        .map(|r| r.split(',').nth(6).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    // serde_json parses floats to within an ulp, not always exactly.
    let moft = s["min_film_m"].as_f64().unwrap();
    assert!(
        (moft - min_film).abs() <= 1e-15 * min_film,
        "MOFT {moft} of the rows run: {min_film}"
    );
    let maps = std::fs::read_to_string(dir.join("pressure_mean.csv")).unwrap();
    assert_eq!(maps.lines().count(), 1 + 48 * 9, "a row per node");
    assert!(!maps.contains("NaN"));
    assert!(dir.join("moft.png").exists() && dir.join("map_pressure_mean.svg").exists());
    assert_eq!(temporaries(dir), Vec::<String>::new());
    if status == "interrupted" {
        assert_eq!(last, Some(crank_deg), "stopped after its last row");
        assert!(s.get("error").is_none());
    } else {
        assert!(last < Some(crank_deg), "the failed step has no row");
        assert!(!s["error"].as_str().unwrap().is_empty());
    }
}

/// A load diagram that a rigid bearing carries easily except at 100° crank,
/// where `1e9` N needs the journal at the wall: the step ending at 100°
/// fails (after its halving), so the run keeps the 24 steps to 96°, writes
/// everything from them with `"status": "failed"`, and exits 1 with the
/// error naming the crank angle.
#[test]
fn a_step_failing_at_a_known_crank_angle_keeps_the_steps_before_it() {
    let dir = TempDir::new("fail-at-100");
    let text = cycle_case("step_deg = 4.0\nmax_step_halvings = 1").replace(
        "cylinder_pressure = \"cycle-pressure.csv\"",
        "diagram = \"spike.csv\"",
    );
    let file = dir.write("spike.toml", &text);
    dir.write(
        "spike.csv",
        "crank_deg,wx_n,wy_n\n0,1000,0\n96,1000,0\n100,1e9,0\n104,1000,0\n720,1000,0\n",
    );
    let file_s = file.display().to_string();
    let out_dir = dir.path().join("out");
    let out = bigend_to(&["run", &file_s], &out_dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let start = format!("error: {file_s}: cycle at crank angle 100.000° (cycle 1): ");
    assert!(stderr.starts_with(&start), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("failed at 100.000° crank (cycle 1)"),
        "{stdout}"
    );
    check_partial(&out_dir, "failed", 100.0, 1, 24);
    assert_eq!(summary(&out_dir)["step_halvings"].as_u64(), Some(1));
}

/// Whether process `pid` catches SIGINT (its handler is installed).
#[cfg(target_os = "linux")]
fn catches_sigint(pid: u32) -> bool {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (2 - 1)) != 0)
}

/// SIGINT to a cycle run that would go on for 10 000 cycles (a periodicity
/// tolerance it never meets): once its handler is installed (seen in
/// `/proc`, so the test does not depend on timing), the signal stops the
/// run after the step it is solving, which is always at least the first;
/// the run writes its outputs marked `"status": "interrupted"` and exits 130.
#[cfg(target_os = "linux")]
#[test]
fn an_interrupted_cycle_run_writes_marked_partial_results() {
    let dir = TempDir::new("interrupt");
    let text = cycle_case("step_deg = 4.0\nmax_cycles = 10000\nperiodicity_tolerance = 1e-300");
    let file = dir.write("long.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let out_dir = dir.path().join("out");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bigend"))
        .args(["run", &file.display().to_string(), "--out"])
        .arg(&out_dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start bigend");
    let start = Instant::now();
    while !catches_sigint(child.id()) {
        assert!(start.elapsed() < Duration::from_secs(30), "no handler");
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(kill.success());
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the run did not stop after SIGINT");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupt: stopping after the current step"),
        "{stderr}"
    );
    let s = summary(&out_dir);
    let (crank_deg, cycle) = (
        s["stopped_at_crank_deg"].as_f64().unwrap(),
        s["stopped_in_cycle"].as_u64().unwrap(),
    );
    let steps = (crank_deg / 4.0).round() as usize;
    assert!(steps >= 1, "{s}");
    assert!(
        stderr.contains(&format!(
            "cycle: interrupted after the step ending at crank angle {crank_deg:.3}° (cycle {cycle})"
        )),
        "{stderr}"
    );
    check_partial(&out_dir, "interrupted", crank_deg, cycle, steps);
}

/// `summary.json` without its wall time (the one figure that may differ).
fn figures(dir: &Path) -> Value {
    let mut s = summary(dir);
    let wall = s.as_object_mut().unwrap().remove("wall_time_s");
    assert!(wall.is_some());
    s
}

/// The same cycle case run by `run` twice, by `sweep` on one and on two
/// threads, and by `compare` gives bitwise the same time series, maps and
/// summary figures, and the two sweeps the same `sweep.csv`.
#[test]
fn runs_are_bitwise_deterministic_across_repeats_jobs_and_commands() {
    let dir = TempDir::new("determinism");
    let text = cycle_case("step_deg = 8.0\nmax_cycles = 2");
    let file = dir.write("det.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let file_s = file.display().to_string();
    let ok = |out: std::process::Output| {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let p = dir.path();
    ok(bigend_to(&["run", &file_s, "--no-plots"], &p.join("run1")));
    ok(bigend_to(&["run", &file_s, "--no-plots"], &p.join("run2")));
    for jobs in ["1", "2"] {
        ok(bigend_to(
            &[
                "sweep",
                &file_s,
                "--set",
                "engine.speed_rpm=5000,6000",
                "--jobs",
                jobs,
                "--no-plots",
            ],
            &p.join(format!("sweep{jobs}")),
        ));
    }
    ok(bigend_to(
        &["compare", &file_s, "--cavitation", "complementarity"],
        &p.join("compare"),
    ));
    let runs = [
        p.join("run1"),
        p.join("run2"),
        p.join("sweep1/point-002"),
        p.join("sweep2/point-002"),
        p.join("compare/complementarity"),
    ];
    let read = |d: &Path, name: &str| std::fs::read(d.join(name)).unwrap();
    for d in &runs[1..] {
        for name in ["timeseries.csv", "pressure_mean.csv"] {
            assert!(
                read(&runs[0], name) == read(d, name),
                "{name}: {}",
                d.display()
            );
        }
        assert_eq!(figures(&runs[0]), figures(d), "{}", d.display());
    }
    assert_eq!(figures(&runs[0])["status"], "ok");
    let other = |k: &str| read(&p.join(format!("sweep{k}/point-001")), "timeseries.csv");
    assert!(other("1") == other("2"));
    assert_ne!(
        other("1"),
        read(&runs[0], "timeseries.csv"),
        "5000 rpm differs"
    );
    let table = |k: &str| read(&p.join(format!("sweep{k}")), "sweep.csv");
    assert!(table("1") == table("2"));
    let csv = String::from_utf8(table("1")).unwrap();
    assert!(csv.starts_with("point,engine.speed_rpm,status,"), "{csv}");
    assert_eq!(csv.lines().filter(|l| l.contains(",ok,")).count(), 2);
}

/// `solver.memory_limit_gib` refuses a run whose estimated memory exceeds
/// it, before the solve, naming the key; kept `--vtk` fields count; the key
/// must be positive.
#[test]
fn the_memory_limit_refuses_a_run_before_it_starts() {
    let dir = TempDir::new("memory");
    let steady = super::BASE.replacen("[model]", "[solver]\nmemory_limit_gib = 1e-4\n[model]", 1);
    let file = dir.write("steady.toml", &steady);
    let file_s = file.display().to_string();
    let out = bigend_to(&["run", &file_s], &dir.path().join("o1"));
    check_error(
        &out,
        &file_s,
        "grid: ",
        "needs 0.0 GiB of memory (limit solver.memory_limit_gib = 0.0001 GiB)",
    );
    // 72 000 steps of 4 fields on 432 nodes are 0.93 GiB of kept frames.
    let text = cycle_case("step_deg = 0.01").replacen(
        "[model]",
        "[solver]\nmemory_limit_gib = 0.5\n[model]",
        1,
    );
    let file = dir.write("vtk.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let file_s = file.display().to_string();
    let out = bigend_to(&["run", &file_s, "--vtk"], &dir.path().join("o2"));
    check_error(
        &out,
        &file_s,
        "grid: ",
        "GiB of memory with the kept fields (--vtk)",
    );
    let zero = super::BASE.replacen("[model]", "[solver]\nmemory_limit_gib = 0\n[model]", 1);
    let file = dir.write("zero.toml", &zero);
    let file_s = file.display().to_string();
    let out = bigend_to(&["run", &file_s], &dir.path().join("o3"));
    check_error(
        &out,
        &file_s,
        "solver.memory_limit_gib: ",
        "must be positive",
    );
}

/// A case file larger than 1 MiB is refused with its size, unread.
#[test]
fn an_oversized_case_file_is_refused() {
    let dir = TempDir::new("big-case");
    let text = format!("{}# {}\n", super::BASE, "x".repeat(2 << 20));
    let file = dir.write("big.toml", &text);
    let file_s = file.display().to_string();
    let out = bigend(&["run", &file_s], Some(dir.path()));
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {file_s}: cannot read: the file has 2.0 MiB, more than the limit of 1.0 MiB"
        )
    );
}
