//! An imported bore shape: extra radial gap on the film grid.
//!
//! A CSV with header `theta_deg,z_m,dh_m` gives the extra radial gap
//! `Δh(θ, z)` (m, positive opens the gap; the `h_prof` term of PHYSICS.md §1)
//! at any set of points, scattered or on a grid; `#` lines are comments. It
//! is interpolated onto the film grid with the operator `I` of
//! [`super::mapping`]:
//!
//! ```text
//! Δh_film = I Δh_points.
//! ```
//!
//! Points all at one axial position (a measured circumferential profile)
//! mean a shape uniform in `z`: periodic linear interpolation in `θ` only.
//! Otherwise the points must cover the whole bearing (Delaunay barycentric
//! interpolation, periodic in θ). Errors name the file and line: a
//! non-numeric or non-finite value, two points at one place (θ modulo 360°),
//! too few points (2 on one z, 3 otherwise), a film node outside the cover.

use super::import::{ElasticDataError, csv_records, finite_field, map_error, read_text};
use super::mapping::{Interpolation, SurfacePoint};
use bigend_kernel::grid::Grid;
use std::path::Path;

/// Reads the bore shape `path` onto the film grid `grid` of a bearing of
/// radius `radius_m`: `Δh` (m) per film node, in film node order.
///
/// # Errors
/// [`ElasticDataError`] naming the file and, where it applies, the line.
pub fn read_bore_shape(
    path: &Path,
    grid: &Grid<f64>,
    radius_m: f64,
) -> Result<Vec<f64>, ElasticDataError> {
    let file = path.display().to_string();
    parse_bore_shape(&read_text(path, &file)?, &file, grid, radius_m)
}

/// [`read_bore_shape`] on the file's contents; `file` names it in messages.
///
/// # Errors
/// [`ElasticDataError`] naming the file and, where it applies, the line.
pub fn parse_bore_shape(
    text: &str,
    file: &str,
    grid: &Grid<f64>,
    radius_m: f64,
) -> Result<Vec<f64>, ElasticDataError> {
    let records = csv_records(text, file, &["theta_deg", "z_m", "dh_m"])?;
    let mut points = Vec::with_capacity(records.len());
    let mut gaps = Vec::with_capacity(records.len());
    let mut lines = Vec::with_capacity(records.len());
    for (line, record) in &records {
        points.push(SurfacePoint {
            theta_deg: finite_field(record, 0, "theta_deg", file, *line)?,
            z_m: finite_field(record, 1, "z_m", file, *line)?,
        });
        gaps.push(finite_field(record, 2, "dh_m", file, *line)?);
        lines.push(*line);
    }
    let interpolation = Interpolation::new(&points, grid, radius_m)
        .map_err(|e| map_error(e, file, &lines, "bore-shape point"))?;
    Ok(interpolation.apply(&gaps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use bigend_kernel::grid::AxialBoundary;

    const R: f64 = 0.025;

    fn grid() -> Grid<f64> {
        Grid::new(36, 5, 0.8, AxialBoundary::Ambient).unwrap()
    }

    fn message(text: &str) -> String {
        parse_bore_shape(text, "bore.csv", &grid(), R)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn tensor_grid_shape_is_reproduced_at_its_nodes() {
        // dh = 1e-6 (1 + z/L) on a 12 × 3 grid: linear in z, reproduced exactly.
        let mut text = String::from("theta_deg,z_m,dh_m\n");
        for i in 0..12 {
            for z in [-0.01, 0.0, 0.01] {
                text += &format!("{},{z},{}\n", i * 30, 1e-6 * (1.0 + z / 0.02));
            }
        }
        let dh = parse_bore_shape(&text, "bore.csv", &grid(), R).unwrap();
        let g = grid();
        for i in 0..g.n_theta() {
            for j in 0..g.n_z() {
                let z = g.zeta(j) * R;
                assert!((dh[g.index(i, j)] - 1e-6 * (1.0 + z / 0.02)).abs() < 1e-18);
            }
        }
    }

    #[test]
    fn lemon_profile_file_is_read() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/elastic");
        let dh = read_bore_shape(&dir.join("bore_profile.csv"), &grid(), R).unwrap();
        let g = grid();
        // Film nodes every 10° coincide with profile points (every 5°).
        for i in 0..g.n_theta() {
            let theta = (10 * i) as f64;
            let psi = (theta - 90.0).abs().min((theta - 270.0).abs()).to_radians();
            let expected = 5e-6 * (1.0 - psi.sin()) / 0.5;
            for j in 0..g.n_z() {
                assert!((dh[g.index(i, j)] - expected).abs() < 1e-18);
            }
        }
        assert_eq!(
            read_bore_shape(&dir.join("missing.csv"), &g, R)
                .unwrap_err()
                .to_string(),
            format!(
                "{}: cannot read the file: No such file or directory (os error 2)",
                dir.join("missing.csv").display()
            )
        );
    }

    #[test]
    fn circumferential_profile_is_uniform_in_z() {
        let text =
            "# measured at mid-width\ntheta_deg,z_m,dh_m\n0,0,0\n90,0,2e-6\n180,0,0\n270,0,2e-6\n";
        let dh = parse_bore_shape(text, "bore.csv", &grid(), R).unwrap();
        let g = grid();
        for j in 0..g.n_z() {
            assert_eq!(dh[g.index(9, j)], 2e-6); // θ = 90°
            assert!((dh[g.index(3, j)] - 2e-6 / 3.0).abs() < 1e-18); // θ = 30°
            assert!((dh[g.index(33, j)] - 2e-6 / 3.0).abs() < 1e-18); // θ = 330°
        }
    }

    #[test]
    fn bad_files_are_named_with_their_line() {
        assert_eq!(
            message("theta_deg,z_m,dh\n"),
            "bore.csv line 1: header must be `theta_deg,z_m,dh_m`, found `theta_deg,z_m,dh`"
        );
        assert_eq!(
            message("theta_deg,z_m,dh_m\n0,0,1e-6\n90,0,abc\n"),
            "bore.csv line 3: dh_m `abc` is not a number"
        );
        assert_eq!(
            message("theta_deg,z_m,dh_m\n0,0,1e-6\n90,NaN,0\n"),
            "bore.csv line 3: z_m `NaN` is not finite"
        );
        assert_eq!(
            message("theta_deg,z_m,dh_m\n0,0,1e-6\n90,0\n"),
            "bore.csv line 3: 2 fields, expected 3 (theta_deg,z_m,dh_m)"
        );
        assert_eq!(
            message("theta_deg,z_m,dh_m\n0,0,1e-6\n90,0,0\n360,0,0\n"),
            "bore.csv line 4: bore-shape point at the same place as line 2 (θ taken modulo 360°)"
        );
        assert_eq!(
            message("theta_deg,z_m,dh_m\n0,0,1e-6\n"),
            "bore.csv: 1 points are too few: at least 2 are needed"
        );
        assert_eq!(message(""), "bore.csv: empty file: no header");
        assert_eq!(
            message(
                "theta_deg,z_m,dh_m\n0,-0.01,0\n120,-0.01,0\n240,-0.01,0\n0,0.005,0\n120,0.005,0\n240,0.005,0\n"
            ),
            "bore.csv: film node θ = 0.0°, z = 10.0 mm lies outside the bore-shape point cover"
        );
    }
}
