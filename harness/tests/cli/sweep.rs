//! `bigend sweep` (issue 11), over the engine speed of a coarsened
//! `hp-steel-8500` fixture: the same `sweep.csv` bitwise with `--jobs 1`
//! and `--jobs 2`; the merge of `--shard 1/2` and `--shard 2/2` equals the
//! unsharded sweep; a point per folder; bad `--set` and `--shard` values are
//! one-line errors.

use super::{TempDir, bigend, fixture};

const CYCLE: &str = include_str!("../data/cycle-case.toml");
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// The coarsening of the fixture for the test suite (each a one-value
/// `--set`, so a constant column of the table): a 32 × 8 grid, 4° steps,
/// one cycle.
const COARSE: [&str; 8] = [
    "--set",
    "grid.circumferential=32",
    "--set",
    "grid.axial=8",
    "--set",
    "cycle.step_deg=4",
    "--set",
    "cycle.max_cycles=1",
];

/// Runs `bigend sweep` of `fixtures/hp-steel-8500.toml` over two speeds
/// with `args` into `dir/out` and returns its sweep.csv.
fn sweep(dir: &TempDir, args: &[&str], out: &str) -> String {
    let file = fixture("hp-steel-8500.toml").display().to_string();
    let out_dir = dir.path().join(out).display().to_string();
    let mut all = vec![
        "sweep",
        file.as_str(),
        "--set",
        "engine.speed_rpm=8500,12500",
        "--no-plots",
        "--out",
        out_dir.as_str(),
    ];
    all.extend_from_slice(&COARSE);
    all.extend_from_slice(args);
    let run = bigend(&all, None);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    std::fs::read_to_string(dir.path().join(out).join("sweep.csv")).unwrap()
}

#[test]
fn jobs_and_shards_give_the_same_table() {
    let dir = TempDir::new("sweep");
    let one = sweep(&dir, &["--jobs", "1"], "one");
    let two = sweep(&dir, &["--jobs", "2"], "two");
    assert_eq!(one, two, "bitwise the same for any --jobs");
    let lines: Vec<&str> = one.lines().collect();
    assert_eq!(lines.len(), 3, "a header and two points");
    assert!(
        lines[0].starts_with("point,engine.speed_rpm,grid.circumferential,"),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains("cdi_max"),
        "the damage figures are swept too"
    );
    assert!(!lines[0].contains("wall_time_s"));
    assert!(lines[2].starts_with("2,12500,32,8,4,1,"), "{}", lines[2]);
    assert!(dir.path().join("one/point-002/summary.json").exists());
    assert!(dir.path().join("one/plots/cdi_max.png").exists());
    sweep(&dir, &["--shard", "1/2"], "s1");
    sweep(&dir, &["--shard", "2/2"], "s2");
    let merged_dir = dir.path().join("merged").display().to_string();
    let s1 = dir.path().join("s1").display().to_string();
    let s2 = dir.path().join("s2").display().to_string();
    let merge = bigend(&["sweep", "--merge", &s2, &s1, "--out", &merged_dir], None);
    assert!(
        merge.status.success(),
        "{}",
        String::from_utf8_lossy(&merge.stderr)
    );
    let merged = std::fs::read_to_string(dir.path().join("merged/sweep.csv")).unwrap();
    assert_eq!(merged, one, "the merged shards are the unsharded sweep");
    let twice = bigend(&["sweep", "--merge", &s1, &s1, "--out", &merged_dir], None);
    assert!(!twice.status.success());
    assert!(String::from_utf8_lossy(&twice.stderr).contains("point 1 is in two shards"));
}

#[test]
fn bad_sweep_options_are_one_line_errors() {
    let dir = TempDir::new("sweep-bad");
    let file = dir.write(
        "sweep.toml",
        &CYCLE.replacen("step_deg = 1.0", "step_deg = 6.0", 1),
    );
    dir.write("cycle-pressure.csv", PRESSURE);
    let file = file.display().to_string();
    for (args, what) in [
        (vec!["--set", "engine.speed_rpm"], "write key=v1,v2"),
        (
            vec!["--set", "engine.speed_rpm=1000", "--shard", "3/2"],
            "--shard \"3/2\"",
        ),
        (
            vec!["--set", "engine.speed_rpm=-5"],
            "engine.speed_rpm: must be positive, got -5 (sweep point 1)",
        ),
    ] {
        let mut all = vec!["sweep", file.as_str()];
        all.extend(args);
        let out = bigend(&all, None);
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(what), "{stderr}");
    }
}
