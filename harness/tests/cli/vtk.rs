//! `bigend run --vtk` (issue 11): the film fields as VTK XML structured
//! grids, read back with vtkio's reader. The cycle averages in
//! `cycle_mean.vts` equal `pressure_mean.csv` value for value (the closing
//! column at 360° repeats the one at 0°), there is one step file per step
//! of the last cycle, and the `.pvd` index lists them in crank-angle order.

use vtkio::model::{Attribute, DataSet, Piece, Vtk};

use super::run_text_with;

const CYCLE: &str = include_str!("../data/cycle-case.toml");
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// The point array `name` of the structured grid in `path`, and the grid's extent sizes.
fn read_array(path: &std::path::Path, name: &str) -> (Vec<f64>, [usize; 3]) {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::StructuredGrid { extent, pieces, .. } = vtk.data else {
        panic!("{}: not a structured grid", path.display());
    };
    let dims = extent.into_dims();
    let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
        panic!("no inline piece");
    };
    let values = piece
        .data
        .point
        .into_iter()
        .find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => d.data.cast_into::<f64>(),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{}: no array {name}", path.display()));
    (values, dims.map(|d| d as usize))
}

#[test]
fn cycle_fields_read_back_equal_to_the_run() {
    let text = CYCLE.replacen("step_deg = 1.0", "step_deg = 4.0\nmax_cycles = 3", 1);
    let options = ["--vtk", "--no-plots"];
    let (dir, _) = run_text_with("vtk", &text, &[("cycle-pressure.csv", PRESSURE)], &options);
    let out_dir = dir.path().join("out");
    let (n_theta, n_z) = (48, 9);
    let (mean, dims) = read_array(&out_dir.join("cycle_mean.vts"), "mean_pressure_pa");
    assert_eq!(dims, [n_z, n_theta + 1, 1]);
    let csv = std::fs::read_to_string(out_dir.join("pressure_mean.csv")).unwrap();
    let expected: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert_eq!(expected.len(), n_theta * n_z);
    assert_eq!(&mean[..expected.len()], &expected[..], "the same numbers");
    assert_eq!(&mean[expected.len()..], &expected[..n_z], "closed at 360°");
    // One file per step of the last cycle, indexed in order.
    let pvd = std::fs::read_to_string(out_dir.join("fields.pvd")).unwrap();
    let entries: Vec<&str> = pvd.lines().filter(|l| l.starts_with("<DataSet")).collect();
    assert_eq!(entries.len(), 180);
    assert!(entries[0].contains("timestep=\"4\"") && entries[0].contains("vtk/step_0001.vts"));
    assert!(entries[179].contains("timestep=\"720\""));
    let (p, _) = read_array(&out_dir.join("vtk/step_0180.vts"), "pressure_pa");
    let (gap, _) = read_array(&out_dir.join("vtk/step_0180.vts"), "gap_m");
    assert!(p.iter().all(|v| v.is_finite() && *v >= -1e-6));
    assert!(gap.iter().all(|h| *h > 0.0 && *h < 1e-3), "gaps in metres");
}

#[test]
fn steady_fields_read_back() {
    let (dir, summary) = run_text_with("vtk-steady", super::BASE, &[], &["--vtk", "--no-plots"]);
    let out_dir = dir.path().join("out");
    let (p, dims) = read_array(&out_dir.join("fields.vts"), "pressure_pa");
    assert_eq!(dims, [40, 121, 1], "the 120 × 40 grid, closed");
    let peak = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let reported = super::num(&summary["max_pressure_pa"]);
    // The summary's peak is the largest nodal pressure (serde_json reads it to an ulp).
    assert!(
        (peak - reported).abs() <= 1e-12 * reported,
        "{peak} vs {reported}"
    );
    let (r, _) = read_array(&out_dir.join("fields.vts"), "void_fraction");
    assert!(r.iter().any(|&v| v > 0.1), "the film cavitates");
}
