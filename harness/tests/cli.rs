//! Integration tests of the `bigend` binary.

#[path = "cli/bad_input.rs"]
mod bad_input;
#[path = "cli/compare.rs"]
mod compare;
#[path = "cli/contact.rs"]
mod contact;
#[path = "cli/cycle_input.rs"]
mod cycle_input;
#[path = "cli/damage.rs"]
mod damage;
#[path = "cli/damage_trends.rs"]
mod damage_trends;
#[path = "cli/elastic.rs"]
mod elastic;
#[path = "cli/plots.rs"]
mod plots;
#[path = "cli/reformation.rs"]
mod reformation;
#[path = "cli/robustness.rs"]
mod robustness;
#[path = "cli/runs.rs"]
mod runs;
#[path = "cli/sweep.rs"]
mod sweep;
#[path = "cli/verification.rs"]
mod verification;
#[path = "cli/verify.rs"]
mod verify;
#[path = "cli/vtk.rs"]
mod vtk;

use core::sync::atomic::{AtomicUsize, Ordering};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// A valid case (the default fixture without comments) to derive bad ones from.
///
/// Its tables after `[case]` are `tests/data/base-tables.toml`, shared with
/// the unit tests of `bigend_harness::case`.
pub const BASE: &str = concat!(
    "[case]\nname = \"base\"\nkind = \"steady\"\n",
    include_str!("data/base-tables.toml"),
    "pressure = 0.0\n",
);

/// A Greenwood–Tripp `[surface]` table (the heavy-contact fixture's surfaces),
/// `tests/data/gt-surface.toml`, shared with the unit tests of
/// `bigend_harness::case`.
pub const GT_SURFACE: &str = include_str!("data/gt-surface.toml");

/// `BASE` with `model.asperity = model` and the `[surface]` table `surface`
/// appended.
pub fn with_contact(model: &str, surface: &str) -> String {
    let base = base_with(
        "cavitation = \"complementarity\"",
        &format!("cavitation = \"complementarity\"\nasperity = \"{model}\""),
    );
    format!("{base}{surface}")
}

/// A fresh, empty folder under the system temp dir, removed on drop.
#[derive(Debug)]
pub struct TempDir(PathBuf);

impl TempDir {
    /// A new folder named after `label`, unique per process and call.
    pub fn new(label: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "bigend-harness-test-{}-{n}-{label}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// Writes `text` to `name` in the folder and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).expect("write case file");
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs the `bigend` binary with `args` in `cwd` (or the current folder).
pub fn bigend(args: &[&str], cwd: Option<&Path>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_bigend"));
    cmd.args(args);
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    cmd.output().expect("run bigend")
}

/// Runs the `bigend` binary with `args` followed by `--out <out>`, in the
/// current folder.
pub fn bigend_to(args: &[&str], out: &Path) -> Output {
    let out = out.display().to_string();
    let mut all = args.to_vec();
    all.extend_from_slice(&["--out", &out]);
    bigend(&all, None)
}

/// Runs `bigend run` on fixture `name` into a temp folder, checks that it
/// succeeds with nothing on stderr, and returns its `summary.json` and the
/// printed table.
pub fn run_fixture(name: &str) -> (Value, String) {
    let dir = TempDir::new(name);
    let out_dir = dir.path().join("out");
    let out = bigend_to(&["run", &fixture(name).display().to_string()], &out_dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: {stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json written");
    let summary = serde_json::from_str(&text).expect("summary.json is JSON");
    (summary, String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Runs `bigend run` on the case `text` (file `<label>.toml`) with the data
/// files `files` (name, contents) beside it, checks that it succeeds, and
/// returns the folder (outputs in `out/`) and its `summary.json`.
pub fn run_text(label: &str, text: &str, files: &[(&str, &str)]) -> (TempDir, Value) {
    run_text_with(label, text, files, &[])
}

/// [`run_text`] with the extra `bigend run` options `options`.
pub fn run_text_with(
    label: &str,
    text: &str,
    files: &[(&str, &str)],
    options: &[&str],
) -> (TempDir, Value) {
    let dir = TempDir::new(label);
    let file = dir
        .write(&format!("{label}.toml"), text)
        .display()
        .to_string();
    for (name, body) in files {
        dir.write(name, body);
    }
    let out_dir = dir.path().join("out");
    let mut args = vec!["run", file.as_str()];
    args.extend_from_slice(options);
    let out = bigend_to(&args, &out_dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json written");
    (
        dir,
        serde_json::from_str(&text).expect("summary.json is JSON"),
    )
}

/// A JSON number as `f64`; NaN if it is not a number.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// `text` (a case derived from `BASE`) on a `circumferential × axial` grid
/// instead of `BASE`'s 120 × 40.
pub fn on_grid(text: &str, circumferential: u32, axial: u32) -> String {
    let text = replaced(
        text,
        "circumferential = 120",
        &format!("circumferential = {circumferential}"),
    );
    replaced(&text, "axial = 40", &format!("axial = {axial}"))
}

/// `text` (a case derived from `BASE`) with `case.name = name` instead of
/// `"base"`.
pub fn named(text: &str, name: &str) -> String {
    replaced(text, "name = \"base\"", &format!("name = \"{name}\""))
}

/// `text` with the first occurrence of `from` (which it must contain) replaced
/// by `to`.
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "case has no {from:?}");
    text.replacen(from, to, 1)
}

/// `BASE` with the first occurrence of `from` replaced by `to`.
pub fn base_with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "BASE has no {from:?}");
    BASE.replacen(from, to, 1)
}

/// The path of a fixture file.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures")
        .join(name)
}
