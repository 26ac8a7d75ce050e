//! Turns the fixture's cylinder-pressure curve into a Rust table, so the
//! firmware (no file system, no parser) and the host read one file:
//! `fixtures/hp-full-load-pressure.csv` (`crank_deg,pressure_pa` rows,
//! `#` comments, one header line). The harness validates the same file
//! when it loads the coarse fixture; the crate's tests compare the loads.

use core::fmt::Write as _;
use std::path::Path;

fn main() {
    let csv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/hp-full-load-pressure.csv");
    println!("cargo::rerun-if-changed={}", csv.display());
    let text = std::fs::read_to_string(&csv).expect("read the cylinder-pressure curve");
    let mut rows = String::new();
    let mut count = 0usize;
    for line in text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .skip(1)
    {
        let mut cols = line
            .split(',')
            .map(|c| c.trim().parse::<f64>().expect("a number"));
        let (angle, pressure) = (
            cols.next().expect("crank_deg"),
            cols.next().expect("pressure_pa"),
        );
        writeln!(rows, "    ({angle:?}, {pressure:?}),").expect("write to a string");
        count += 1;
    }
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("cylinder_pressure.rs");
    let code = format!(
        "/// The cylinder-pressure samples `(crank angle °, gauge pressure Pa)` of\n\
         /// `fixtures/hp-full-load-pressure.csv`, in file order.\n\
         pub const CYLINDER_PRESSURE: [(f64, f64); {count}] = [\n{rows}];\n"
    );
    std::fs::write(out, code).expect("write the generated table");
}
