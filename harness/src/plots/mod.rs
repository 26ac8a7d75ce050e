//! Plots of a run, written after the solve (plotters; each as PNG and SVG).
//!
//! A cycle run writes, into its output folder:
//!
//! * `moft`: the minimum film thickness and its shell angle over the cycle;
//! * `peak_pressures`: the peak film and asperity pressures over the cycle;
//! * `friction_power`: the friction power over the cycle;
//! * `load_polar`: the polar load diagram in the rod frame (the force on
//!   the bore), the crank angle marked every 90°;
//! * `orbit`: the journal orbit `e/c` inside the clearance circle, the
//!   crank angle marked every 90°;
//! * `map_pressure_mean`: the cycle-averaged film pressure on the unrolled
//!   bearing; `map_pressure_peak`: the film pressure at the crank angle of
//!   the peak film pressure; `map_void_fraction`: the void fraction at
//!   `cycle.void_map_crank_deg` (default the MOFT's crank angle); with
//!   damage laws `map_cdi` and `map_wear`.
//!
//! A steady run writes `map_pressure` and `map_void_fraction` (the film on
//! the unrolled bearing) and `midplane_pressure` (pressure and void
//! fraction along θ in the row nearest the mid-plane).
//!
//! `bigend run --no-plots` skips them.
//!
//! `bigend verify` writes into `DIR/plots/` each quantity checked on several
//! cases against the eccentricity ratio, the `timeseries.csv` column of a
//! cycle case against its reference curve, and each grid-convergence study.

mod figure;
mod lines;
mod maps;

use std::path::{Path, PathBuf};

use crate::case::{Case, SupplyKind};
use crate::cycle::CycleOutcome;
use crate::damage::{DamageMap, WEAR_MAP};
use crate::error::Error;
use crate::solve::Outcome;
use figure::render;
use lines::{Chart, Mark, Stack};
use maps::{Feature, MapFigure};

/// The supply features of `case` for a map (mm and degrees).
fn features(case: &Case) -> Vec<Feature> {
    case.supplies
        .iter()
        .map(|s| match s.kind {
            SupplyKind::AxialGroove => Feature::Groove(s.angle_deg),
            SupplyKind::Hole { z, diameter } => Feature::Hole(s.angle_deg, z * 1e3, diameter * 1e3),
            SupplyKind::CrankpinHole { z, diameter } => Feature::Track(z * 1e3, diameter * 1e3),
        })
        .collect()
}

/// A map of `values` (in the plotted unit) on the grid of node columns
/// `theta_deg` (degrees) and rows `z_m` (m).
fn map(
    case: &Case,
    (theta_deg, z_m): (&[f64], &[f64]),
    title: &str,
    unit: &str,
    values: Vec<f64>,
) -> MapFigure {
    let radius_mm = 0.5 * case.bearing.diameter * 1e3;
    MapFigure {
        title: format!("{}: {title}", case.name),
        unit: unit.to_owned(),
        theta_deg: theta_deg.to_vec(),
        z_mm: z_m.iter().map(|z| z * 1e3).collect(),
        values,
        features: features(case),
        deg_per_mm: 180.0 / (core::f64::consts::PI * radius_mm),
    }
}

/// Writes the plots of the cycle run `outcome` of `case` into `dir`.
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_cycle_plots(
    dir: &Path,
    case: &Case,
    outcome: &CycleOutcome,
) -> Result<Vec<PathBuf>, Error> {
    let rows = &outcome.rows;
    let series = |f: &dyn Fn(&crate::cycle::CycleRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.crank_deg, f(r))).collect()
    };
    let name = &case.name;
    let crank = "crank angle φ [deg]";
    let mut written = Vec::new();
    let moft = Stack {
        charts: vec![
            Chart::new(
                &format!("{name}: minimum film thickness"),
                crank,
                "MOFT [µm]",
            )
            .with("minimum film", series(&|r| r.min_film_m * 1e6), Mark::Line)
            .over_crank_angle(),
            Chart::new("where it sits", crank, "shell angle [deg]")
                .with(
                    "angle of the minimum film",
                    series(&|r| r.min_film_angle_deg),
                    Mark::Dots,
                )
                .over_crank_angle(),
        ],
        size: (1000, 800),
    };
    written.extend(render(&moft, dir, "moft")?);
    let pressures = Stack::single(
        Chart::new(&format!("{name}: peak pressures"), crank, "pressure [MPa]")
            .with(
                "peak film pressure",
                series(&|r| r.max_pressure_pa * 1e-6),
                Mark::Line,
            )
            .with(
                "peak asperity pressure",
                series(&|r| r.max_asperity_pressure_pa * 1e-6),
                Mark::Line,
            )
            .over_crank_angle(),
        (1000, 600),
    );
    written.extend(render(&pressures, dir, "peak_pressures")?);
    let friction = Stack::single(
        Chart::new(
            &format!("{name}: friction power"),
            crank,
            "friction power [W]",
        )
        .with(
            "friction power",
            series(&|r| r.friction_power_w),
            Mark::Line,
        )
        .over_crank_angle(),
        (1000, 600),
    );
    written.extend(render(&friction, dir, "friction_power")?);
    let every_90 = |point: &dyn Fn(&crate::cycle::CycleRow) -> (f64, f64)| {
        rows.iter()
            .filter(|r| (r.crank_deg % 90.0).abs() < 1e-9)
            .map(|r| {
                let (x, y) = point(r);
                (x, y, format!("{:.0}°", r.crank_deg), r.crank_deg > 360.0)
            })
            .collect::<Vec<_>>()
    };
    let load = |r: &crate::cycle::CycleRow| (r.wx_n * 1e-3, r.wy_n * 1e-3);
    let w_max = rows
        .iter()
        .map(|r| r.wx_n.hypot(r.wy_n))
        .fold(0.0, f64::max)
        * 1e-3
        * 1.08;
    let mut polar = Chart::new(
        &format!("{name}: polar load diagram (rod frame, force on the bore)"),
        "W_x [kN] (along the rod, + towards the small end)",
        "W_y [kN]",
    )
    .with("load", rows.iter().map(load).collect(), Mark::Line);
    polar.markers = every_90(&load);
    polar.x_range = Some((-w_max.max(1e-9), w_max.max(1e-9)));
    polar.y_range = polar.x_range;
    written.extend(render(
        &Stack::single(polar, (800, 800)),
        dir,
        "load_polar",
    )?);
    let c = outcome.clearance;
    let orbit_point = |r: &crate::cycle::CycleRow| (r.ex_m / c, r.ey_m / c);
    let e_max = rows
        .iter()
        .map(|r| r.eccentricity_ratio)
        .fold(1.0, f64::max)
        * 1.08;
    let circle = (0..=180)
        .map(|k| {
            let a = f64::from(k) / 180.0 * core::f64::consts::TAU;
            (a.cos(), a.sin())
        })
        .collect();
    let mut orbit = Chart::new(
        &format!("{name}: journal orbit (rod frame)"),
        "e_x / c [–]",
        "e_y / c [–]",
    )
    .with(
        "journal centre",
        rows.iter().map(orbit_point).collect(),
        Mark::Line,
    )
    .with("clearance circle |e| = c", circle, Mark::Dashed);
    orbit.markers = every_90(&orbit_point);
    orbit.x_range = Some((-e_max, e_max));
    orbit.y_range = orbit.x_range;
    written.extend(render(&Stack::single(orbit, (800, 800)), dir, "orbit")?);
    let grid = (&outcome.maps.theta_deg[..], &outcome.maps.z_m[..]);
    let mean = map(
        case,
        grid,
        "cycle-averaged film pressure",
        "mean film pressure [MPa]",
        outcome.maps.film.iter().map(|p| p * 1e-6).collect(),
    );
    written.extend(render(&mean, dir, "map_pressure_mean")?);
    let snaps = &outcome.snapshots;
    let peak = map(
        case,
        grid,
        &format!(
            "film pressure at the peak (crank angle {:.1}°)",
            snaps.peak_pressure.crank_deg
        ),
        "film pressure [MPa]",
        snaps
            .peak_pressure
            .values
            .iter()
            .map(|p| p * 1e-6)
            .collect(),
    );
    written.extend(render(&peak, dir, "map_pressure_peak")?);
    let void = map(
        case,
        grid,
        &format!(
            "void fraction at crank angle {:.1}°{}",
            snaps.void_fraction.crank_deg,
            if case
                .cycle
                .as_ref()
                .is_some_and(|c| c.void_map_crank_deg.is_some())
            {
                ""
            } else {
                " (the MOFT's)"
            }
        ),
        "void fraction r [–]",
        snaps.void_fraction.values.clone(),
    );
    written.extend(render(&void, dir, "map_void_fraction")?);
    for DamageMap {
        name: map_name,
        values,
    } in &outcome.damage
    {
        let figure = match *map_name {
            "cdi_m3_per_s" => map(
                case,
                grid,
                "cavitation damage index (last cycle)",
                "CDI [mm³/s per node]",
                values.iter().map(|v| v * 1e9).collect(),
            ),
            m if m == WEAR_MAP => map(
                case,
                grid,
                "Archard wear of the running surface per cycle",
                "wear depth [nm]",
                values.iter().map(|v| v * 1e9).collect(),
            ),
            _ => continue,
        };
        let stem = if *map_name == WEAR_MAP {
            "map_wear"
        } else {
            "map_cdi"
        };
        written.extend(render(&figure, dir, stem)?);
    }
    Ok(written)
}

/// Writes the plots of the steady run `outcome` of `case` into `dir`.
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_steady_plots(
    dir: &Path,
    case: &Case,
    outcome: &Outcome,
) -> Result<Vec<PathBuf>, Error> {
    let f = &outcome.fields;
    let grid = (&f.theta_deg[..], &f.z_m[..]);
    let mut written = Vec::new();
    let pressure = map(
        case,
        grid,
        "film pressure",
        "film pressure [MPa]",
        f.pressure_pa.iter().map(|p| p * 1e-6).collect(),
    );
    written.extend(render(&pressure, dir, "map_pressure")?);
    let void = map(
        case,
        grid,
        "void fraction (cavitated film)",
        "void fraction r [–]",
        f.void_fraction.clone(),
    );
    written.extend(render(&void, dir, "map_void_fraction")?);
    let n_z = f.z_m.len();
    let mid = (0..n_z)
        .min_by(|&a, &b| f.z_m[a].abs().total_cmp(&f.z_m[b].abs()))
        .unwrap_or(0);
    let along = |field: &[f64], scale: f64| -> Vec<(f64, f64)> {
        f.theta_deg
            .iter()
            .enumerate()
            .map(|(i, &theta)| (theta, field[i * n_z + mid] * scale))
            .collect()
    };
    let shell = "shell angle θ [deg]";
    let mut top = Chart::new(
        &format!(
            "{}: mid-plane pressure (z = {:.2} mm)",
            case.name,
            f.z_m[mid] * 1e3
        ),
        shell,
        "film pressure [MPa]",
    )
    .with("film pressure", along(&f.pressure_pa, 1e-6), Mark::Line);
    top.x_range = Some((0.0, 360.0));
    let mut bottom = Chart::new("cavitated zone", shell, "void fraction r [–]").with(
        "void fraction",
        along(&f.void_fraction, 1.0),
        Mark::Line,
    );
    bottom.x_range = Some((0.0, 360.0));
    let profile = Stack {
        charts: vec![top, bottom],
        size: (1000, 800),
    };
    written.extend(render(&profile, dir, "midplane_pressure")?);
    Ok(written)
}

/// Writes one plot per figure column of a sweep table (`header`, `rows`;
/// column 0 the point, then `keys` columns that are not figures: the swept
/// keys and the status) against the first swept key,
/// when its values are numbers; into `dir`.
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_sweep_plots(
    dir: &Path,
    header: &[String],
    rows: &[Vec<String>],
    keys: usize,
) -> Result<Vec<PathBuf>, Error> {
    let Some(x_key) = header.get(1) else {
        return Ok(Vec::new());
    };
    let xs: Option<Vec<f64>> = rows.iter().map(|r| r.get(1)?.parse().ok()).collect();
    let Some(xs) = xs else {
        return Ok(Vec::new());
    };
    crate::report::create_dir(dir)?;
    let mut written = Vec::new();
    for (c, name) in header.iter().enumerate().skip(1 + keys) {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .zip(&xs)
            .filter_map(|(r, &x)| Some((x, r.get(c)?.parse::<f64>().ok()?)))
            .collect();
        if points.is_empty() {
            continue;
        }
        let chart = Chart::new(&format!("{name} against {x_key}"), x_key, name).with(
            name,
            points,
            Mark::Line,
        );
        let stem: String = name
            .chars()
            .map(|ch| {
                if ch.is_ascii_alphanumeric() || ch == '_' {
                    ch
                } else {
                    '_'
                }
            })
            .collect();
        written.extend(render(&Stack::single(chart, (900, 560)), dir, &stem)?);
    }
    Ok(written)
}

/// Writes, for each quantity of `checks` that several cases check, bigend
/// and the reference against the eccentricity ratio into `dir`.
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_verification_plots(
    dir: &Path,
    checks: &[crate::verify::Check],
) -> Result<Vec<PathBuf>, Error> {
    // A family is the case name without its last `-` part (`rb-ld1-eps06`: `rb-ld1`).
    let family = |c: &crate::verify::Check| {
        c.case
            .rsplit_once('-')
            .map_or(c.case.clone(), |(f, _)| f.to_owned())
    };
    let mut groups: Vec<(String, &str)> = checks
        .iter()
        .map(|c| (family(c), c.quantity.as_str()))
        .collect();
    groups.sort_unstable();
    groups.dedup();
    let mut written = Vec::new();
    for (fam, q) in groups {
        let mut pairs: Vec<(f64, f64, Option<f64>)> = checks
            .iter()
            .filter(|c| c.quantity == q && family(c) == fam)
            .filter_map(|c| Some((c.eccentricity_ratio?, c.reference, c.value)))
            .collect();
        if pairs.len() < 2 {
            continue;
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        crate::report::create_dir(dir)?;
        let chart = Chart::new(
            &format!("verification: {q}, {fam} cases"),
            "eccentricity ratio ε [–]",
            &quantity_label(q),
        )
        .with(
            "bigend",
            pairs.iter().filter_map(|p| Some((p.0, p.2?))).collect(),
            Mark::Line,
        )
        .with(
            "reference",
            pairs.iter().map(|p| (p.0, p.1)).collect(),
            Mark::Dots,
        );
        written.extend(render(
            &Stack::single(chart, (900, 560)),
            dir,
            &format!("verify_{fam}_{q}"),
        )?);
    }
    Ok(written)
}

/// An axis label for the summary key `key`: its words and the unit its
/// suffix names (`load_n`: `load [N]`, `sommerfeld`: `sommerfeld [–]`).
fn quantity_label(key: &str) -> String {
    const UNITS: [(&str, &str); 7] = [
        ("_m3s", "m³/s"),
        ("_deg", "deg"),
        ("_pa", "Pa"),
        ("_n", "N"),
        ("_m", "m"),
        ("_w", "W"),
        ("_s", "s"),
    ];
    let (name, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| Some((key.strip_suffix(suffix)?, *unit)))
        .unwrap_or((key, "–"));
    format!("{} [{unit}]", name.replace('_', " "))
}

/// Writes `verify_<case>_<column>`: the `timeseries.csv` column `column` of
/// the cycle case `case` (`bigend`) against its reference curve over the
/// crank angle, and below it their difference (the reference interpolated
/// linearly at bigend's crank angles).
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_curve_plot(
    dir: &Path,
    case: &str,
    column: &str,
    bigend: &[(f64, f64)],
    reference: &[(f64, f64)],
) -> Result<Vec<PathBuf>, Error> {
    crate::report::create_dir(dir)?;
    let crank = "crank angle φ [deg] (time t = φ/ω)";
    let label = quantity_label(column);
    let at = |x: f64| {
        let k = reference
            .partition_point(|p| p.0 < x)
            .clamp(1, reference.len() - 1);
        let ((x0, y0), (x1, y1)) = (reference[k - 1], reference[k]);
        y0 + (x - x0) / (x1 - x0) * (y1 - y0)
    };
    let mut top = Chart::new(
        &format!("verification: {case}, {column} over the cycle"),
        crank,
        &label,
    )
    .with("bigend", bigend.to_vec(), Mark::Line)
    .with("closed form", reference.to_vec(), Mark::Dots)
    .over_crank_angle();
    top.legend_lower_right = true;
    let mut charts = vec![top];
    if reference.len() >= 2 {
        charts.push(
            Chart::new(
                "bigend − closed form",
                crank,
                &format!("difference {label}"),
            )
            .with(
                "difference",
                bigend.iter().map(|&(x, y)| (x, y - at(x))).collect(),
                Mark::Line,
            )
            .over_crank_angle(),
        );
    }
    let figure = Stack {
        charts,
        size: (1000, 800),
    };
    Ok(render(&figure, dir, &format!("verify_{case}_{column}"))?.to_vec())
}

/// Writes `verify_convergence_<case>_<quantity>`: the studied quantity on
/// each grid against the circumferential spacing, with its Richardson limit.
///
/// # Errors
/// [`Error::Write`] naming the file.
pub fn write_convergence_plot(
    dir: &Path,
    study: &crate::verify::Study,
) -> Result<Vec<PathBuf>, Error> {
    let values = study.values();
    let Some(&(coarsest, _)) = values.first() else {
        return Ok(Vec::new());
    };
    crate::report::create_dir(dir)?;
    let q = &study.quantity;
    let order = study
        .convergence(values.len() - 1)
        .and_then(|c| c.observed_order)
        .map_or_else(|| "–".to_owned(), |p| format!("{p:.2}"));
    let mut chart = Chart::new(
        &format!(
            "grid convergence: {q}, {} (observed order {order})",
            study.case
        ),
        "circumferential spacing Δθ = 360°/Nθ [deg] (Nz refined alike)",
        &quantity_label(q),
    )
    .with("bigend", values.clone(), Mark::Line);
    chart.markers = study
        .refinement
        .iter()
        .flat_map(|r| &r.levels)
        .zip(&values)
        .map(|(l, &(x, y))| (x, y, format!("{} x {}", l.grid[0], l.grid[1]), true))
        .collect();
    if let Some(limit) = study.limit() {
        chart = chart.with(
            "Richardson limit (Δθ → 0)",
            vec![(0.0, limit), (coarsest, limit)],
            Mark::Dashed,
        );
    }
    chart.x_range = Some((0.0, coarsest * 1.12));
    Ok(render(
        &Stack::single(chart, (900, 560)),
        dir,
        &format!("verify_convergence_{}_{q}", study.case),
    )?
    .to_vec())
}
