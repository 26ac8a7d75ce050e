//! Results: the `summary.json` record, the fixed-width result table, and
//! JSON output.

use core::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::case::{
    Asperity, Case, FlowFactorModel, Linear, SteadyTarget, couette_name, pair_function_name,
};
use crate::damage::DamageSummary;
use crate::error::Error;
use crate::solve::Outcome;

/// A position on the bore surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SurfacePoint {
    /// Shell angle, degrees in `[0, 360)`.
    pub theta_deg: f64,
    /// Axial position, m (0 = mid-plane).
    pub z_m: f64,
}

impl SurfacePoint {
    fn from_kernel(at: [f64; 2]) -> Self {
        Self {
            theta_deg: at[0].to_degrees().rem_euclid(360.0),
            z_m: at[1],
        }
    }
}

/// The content of `summary.json` for one steady run (SI units unless the key
/// says otherwise).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Path of the case file.
    pub case_file: String,
    /// Case kind (`"steady"`).
    pub kind: &'static str,
    /// How the run ended: `"ok"` (a steady run that fails writes no summary).
    pub status: &'static str,
    /// `"position"` (prescribed eccentricity) or `"load"` (prescribed load).
    pub prescribed: &'static str,
    /// Cavitation formulation.
    pub cavitation: &'static str,
    /// Linear solver of the complementarity Newton (`solver.linear` resolved
    /// for the grid; `"none"` for p-θ).
    pub linear_solver: &'static str,
    /// Pair function of the complementarity Newton (`solver.pair_function`;
    /// `"none"` for p-θ).
    pub pair_function: &'static str,
    /// Asperity contact model (`model.asperity`).
    pub asperity: &'static str,
    /// Average-flow model (`model.flow_factors`).
    pub flow_factors: &'static str,
    /// Couette scheme (`solver.couette`).
    pub couette: &'static str,
    /// Grid `[Nθ, Nz]`.
    pub grid: [usize; 2],
    /// Journal speed, rev/min.
    pub speed_rpm: f64,
    /// Journal angular speed `ω`, rad/s.
    pub journal_speed_rad_s: f64,
    /// Sliding speed `U = ω R`, m/s.
    pub sliding_speed_m_s: f64,
    /// Load magnitude `|W|`, N.
    pub load_n: f64,
    /// Load vector `(W_x, W_y)` (force of the film on the bore), N.
    pub load_vector_n: [f64; 2],
    /// Prescribed load vector, N (prescribed-load cases only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_target_n: Option<[f64; 2]>,
    /// Share of the load vector carried by the film pressure, N.
    pub film_load_vector_n: [f64; 2],
    /// Share of the load vector carried by asperity contact, N.
    pub asperity_load_vector_n: [f64; 2],
    /// `|W_asp|/|W|` (`null` without load).
    pub asperity_load_share: Option<f64>,
    /// Attitude angle from the load to the displacement, degrees.
    pub attitude_angle_deg: f64,
    /// Eccentricity ratio `|e|/c_op`.
    pub eccentricity_ratio: f64,
    /// Journal displacement `(e_x, e_y)`, m.
    pub displacement_m: [f64; 2],
    /// Sommerfeld number.
    pub sommerfeld: f64,
    /// Largest film pressure, Pa.
    pub max_pressure_pa: f64,
    /// Where the pressure is largest.
    pub max_pressure_at: SurfacePoint,
    /// Smallest film thickness, m.
    pub min_film_m: f64,
    /// Where the film is thinnest.
    pub min_film_at: SurfacePoint,
    /// Largest asperity contact pressure, Pa.
    pub max_asperity_pressure_pa: f64,
    /// Where the asperity contact pressure is largest (absent without contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_asperity_pressure_at: Option<SurfacePoint>,
    /// Real contact area over nominal area, averaged over the bearing surface.
    pub contact_area_fraction: f64,
    /// Friction force on the journal, N (positive resists positive
    /// rotation): fluid plus asperity shear.
    pub friction_force_n: f64,
    /// Fluid shear part of the friction force, N.
    pub fluid_friction_force_n: f64,
    /// Asperity shear part `μ_b ∫ p_asp dA` of the friction force, N.
    pub asperity_friction_force_n: f64,
    /// Friction coefficient `F/|W|` (`null` without load).
    pub friction_coefficient: Option<f64>,
    /// Friction power `F U` (the kernel's `friction_power`), W.
    pub friction_power_w: f64,
    /// Side leakage through both edges, m³/s.
    pub side_flow_m3s: f64,
    /// Net flow from the supplies into the film, m³/s.
    pub supply_flow_m3s: f64,
    /// Gross flow from the supplies into the film, m³/s.
    pub inlet_flow_m3s: f64,
    /// Cavitated area fraction.
    pub cavitated_fraction: f64,
    /// Newton iterations (or sweeps) of the (final) film solve.
    pub newton_iterations: u32,
    /// GMRES iterations of the (final) film solve (0 for direct solves).
    pub krylov_iterations: u32,
    /// Final scaled mass residual of the film solve (dimensionless).
    pub mass_residual: f64,
    /// Final complementarity residual of the film solve (dimensionless).
    pub complementarity_residual: f64,
    /// Operating radial clearance `c_op`, m.
    pub operating_clearance_m: f64,
    /// Cold (assembly) radial clearance, m.
    pub cold_clearance_m: f64,
    /// The elastic deformation (cases with `[elastic]` other than rigid).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elastic: Option<ElasticSummary>,
    /// Newton iterations of the load balance (prescribed-load cases only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_balance_iterations: Option<u32>,
    /// Relative load residual (prescribed-load cases only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_residual: Option<f64>,
    /// Film solves of the load balance (prescribed-load cases only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_solves: Option<u32>,
    /// Film iterations summed over all film solves of the load balance
    /// (prescribed-load cases only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_iterations_total: Option<u32>,
    /// Wall time of setup and solve, s.
    pub wall_time_s: f64,
    /// The fretting figures (`damage.fretting_history`; set by the run).
    #[serde(flatten)]
    pub damage: DamageSummary,
}

/// The elastic part of a steady summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ElasticSummary {
    /// `elastic.model`.
    pub model: &'static str,
    /// Modes of a modal compliance (0 otherwise).
    pub modes: usize,
    /// Largest opening deflection, m.
    pub max_deflection_m: f64,
    /// Largest closing deflection (most negative), m.
    pub min_deflection_m: f64,
    /// Iterations of the partitioned elastic iteration.
    pub iterations: u32,
    /// Final `max |C f − δ| / c`.
    pub residual: f64,
}

impl Summary {
    /// The summary of `outcome`, a run of `case` read from `file`.
    pub fn new(case: &Case, file: &Path, outcome: &Outcome) -> Self {
        let s = &outcome.solution;
        let steady = &outcome.steady;
        let omega = steady.omega();
        let u = omega * 0.5 * case.bearing.diameter;
        let balance = outcome.balance;
        Self {
            case: case.name.clone(),
            case_file: file.display().to_string(),
            kind: case.kind.name(),
            status: "ok",
            prescribed: match steady.target {
                SteadyTarget::Position { .. } => "position",
                SteadyTarget::Load { .. } => "load",
            },
            cavitation: outcome.cavitation.name(),
            linear_solver: outcome.linear.map_or("none", Linear::name),
            pair_function: pair_function_of(case, outcome.linear),
            asperity: outcome.asperity.name(),
            flow_factors: outcome.flow_factors.name(),
            couette: couette_name(case.solver.couette),
            grid: [outcome.grid.circumferential, outcome.grid.axial],
            speed_rpm: steady.speed_rpm,
            journal_speed_rad_s: omega,
            sliding_speed_m_s: u,
            load_n: s.load_magnitude,
            load_vector_n: s.load,
            load_target_n: balance.map(|b| b.target_n),
            film_load_vector_n: s.film_load,
            asperity_load_vector_n: s.asperity_load,
            asperity_load_share: (s.load_magnitude > 0.0)
                .then(|| s.asperity_load[0].hypot(s.asperity_load[1]) / s.load_magnitude),
            attitude_angle_deg: s.attitude_angle.to_degrees(),
            eccentricity_ratio: s.eccentricity_ratio,
            displacement_m: s.displacement,
            sommerfeld: s.sommerfeld,
            max_pressure_pa: s.max_pressure,
            max_pressure_at: SurfacePoint::from_kernel(s.max_pressure_at),
            min_film_m: s.min_film,
            min_film_at: SurfacePoint::from_kernel(s.min_film_at),
            max_asperity_pressure_pa: s.max_asperity_pressure,
            max_asperity_pressure_at: (s.max_asperity_pressure > 0.0)
                .then(|| SurfacePoint::from_kernel(s.max_asperity_pressure_at)),
            contact_area_fraction: s.contact_area_fraction,
            friction_force_n: s.friction_force,
            fluid_friction_force_n: s.fluid_friction_force,
            asperity_friction_force_n: s.asperity_friction_force,
            friction_coefficient: (s.load_magnitude > 0.0)
                .then(|| s.friction_force / s.load_magnitude),
            friction_power_w: s.friction_power,
            side_flow_m3s: s.side_flow,
            supply_flow_m3s: s.supply_flow,
            inlet_flow_m3s: s.inlet_flow,
            cavitated_fraction: s.cavitated_fraction,
            newton_iterations: s.film.iterations,
            krylov_iterations: s.film.krylov_iterations,
            mass_residual: s.film.mass_residual,
            complementarity_residual: s.film.complementarity_residual,
            operating_clearance_m: s.clearance,
            cold_clearance_m: case.bearing.radial_clearance,
            elastic: outcome.deformation.map(|d| ElasticSummary {
                model: d.model,
                modes: d.modes,
                max_deflection_m: d.max_m,
                min_deflection_m: d.min_m,
                iterations: d.iterations,
                residual: d.residual,
            }),
            load_balance_iterations: balance.map(|b| b.iterations),
            load_residual: balance.map(|b| b.load_residual),
            film_solves: balance.map(|b| b.film_solves),
            film_iterations_total: balance.map(|b| b.film_iterations),
            wall_time_s: outcome.wall_time.as_secs_f64(),
            damage: DamageSummary::default(),
        }
    }

    /// The fixed-width result table printed by `bigend run`.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let mut row = |label: &str, value: String, unit: &str| {
            let line = format!("  {label:<26}{value:>14}  {unit}");
            let _ = writeln!(t, "{}", line.trim_end());
        };
        let sci = |x: f64| format!("{x:.5e}");
        let fix = |x: f64, d: usize| format!("{x:.d$}");
        let fix_opt = |x: Option<f64>, d: usize| x.map_or_else(|| "-".to_owned(), |x| fix(x, d));
        row("grid", format!("{} x {}", self.grid[0], self.grid[1]), "");
        row("speed", fix(self.speed_rpm, 1), "rpm");
        row("eccentricity ratio", fix(self.eccentricity_ratio, 6), "");
        row("load", sci(self.load_n), "N");
        row("  W_x", sci(self.load_vector_n[0]), "N");
        row("  W_y", sci(self.load_vector_n[1]), "N");
        row("attitude angle", fix(self.attitude_angle_deg, 4), "deg");
        row("Sommerfeld number", sci(self.sommerfeld), "");
        row("max pressure", sci(self.max_pressure_pa), "Pa");
        row(
            "  at theta, z",
            fix(self.max_pressure_at.theta_deg, 2),
            &format!("deg, {:.3} mm", self.max_pressure_at.z_m * 1e3),
        );
        row("min film", sci(self.min_film_m), "m");
        row(
            "  at theta, z",
            fix(self.min_film_at.theta_deg, 2),
            &format!("deg, {:.3} mm", self.min_film_at.z_m * 1e3),
        );
        let contact = self.asperity != Asperity::None.name();
        if contact {
            row(
                "asperity load share",
                fix_opt(self.asperity_load_share, 6),
                "",
            );
            row(
                "max asperity pressure",
                sci(self.max_asperity_pressure_pa),
                "Pa",
            );
            if let Some(at) = self.max_asperity_pressure_at {
                row(
                    "  at theta, z",
                    fix(at.theta_deg, 2),
                    &format!("deg, {:.3} mm", at.z_m * 1e3),
                );
            }
            row("contact area fraction", sci(self.contact_area_fraction), "");
        }
        row("friction force", sci(self.friction_force_n), "N");
        if contact {
            row("  fluid shear", sci(self.fluid_friction_force_n), "N");
            row("  asperity shear", sci(self.asperity_friction_force_n), "N");
        }
        row(
            "friction coefficient",
            self.friction_coefficient
                .map_or_else(|| "-".to_owned(), sci),
            "",
        );
        row("friction power", sci(self.friction_power_w), "W");
        row("side flow", sci(self.side_flow_m3s), "m3/s");
        row("supply flow (net)", sci(self.supply_flow_m3s), "m3/s");
        row("cavitated fraction", fix(self.cavitated_fraction, 6), "");
        row("operating clearance", sci(self.operating_clearance_m), "m");
        if let Some(e) = &self.elastic {
            row("elastic deflection max", sci(e.max_deflection_m), "m");
            row("elastic deflection min", sci(e.min_deflection_m), "m");
            row("elastic iterations", e.iterations.to_string(), "");
        }
        // Newton iterations (complementarity) or relaxation sweeps (p-θ).
        row("film iterations", self.newton_iterations.to_string(), "");
        if self.krylov_iterations > 0 {
            row("GMRES iterations", self.krylov_iterations.to_string(), "");
        }
        row("mass residual", sci(self.mass_residual), "");
        row(
            "complementarity residual",
            sci(self.complementarity_residual),
            "",
        );
        if let (Some(it), Some(res), Some(n)) = (
            self.load_balance_iterations,
            self.load_residual,
            self.film_solves,
        ) {
            row("load balance iterations", it.to_string(), "");
            row("load residual", sci(res), "");
            row("film solves", n.to_string(), "");
        }
        if let Some(n) = self.film_iterations_total {
            row("film iterations (all)", n.to_string(), "");
        }
        for (label, value) in self.damage.lines() {
            row(label, value, "");
        }
        row("wall time", fix(self.wall_time_s, 3), "s");
        let asperity = if contact {
            format!(", asperity {}", self.asperity)
        } else {
            String::new()
        };
        let flow_factors = if self.flow_factors == FlowFactorModel::None.name() {
            String::new()
        } else {
            format!(", flow factors {}", self.flow_factors)
        };
        format!(
            "{} ({}, {}{}{asperity}{flow_factors}, couette {}, prescribed {})\n{t}",
            self.case,
            self.kind,
            self.cavitation,
            linear_note(self.linear_solver),
            self.couette,
            self.prescribed
        )
    }
}

/// The `pair_function` of a summary: `solver.pair_function` of `case` for a
/// complementarity run (one with a linear solver), `"none"` for p-θ.
pub fn pair_function_of(case: &Case, linear: Option<Linear>) -> &'static str {
    linear.map_or("none", |_| pair_function_name(case.solver.pair_function))
}

/// ` (multigrid)` after the formulation in a headline, nothing for the
/// block-cyclic default or p-θ.
pub fn linear_note(linear_solver: &str) -> String {
    if linear_solver == Linear::BlockCyclic.name() || linear_solver == "none" {
        String::new()
    } else {
        format!(" ({linear_solver})")
    }
}

/// Creates folder `dir` (and its parents).
///
/// # Errors
/// [`Error::Write`].
pub fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })
}

/// Writes `value` as pretty JSON (with a final newline) to `dir/name`, creating `dir`
/// (atomically, [`crate::atomic`]).
///
/// # Errors
/// [`Error::Write`].
pub fn write_json<T: Serialize>(dir: &Path, name: &str, value: &T) -> Result<PathBuf, Error> {
    create_dir(dir)?;
    let path = dir.join(name);
    let mut text = serde_json::to_string_pretty(value).map_err(|e| Error::Write {
        path: path.clone(),
        source: e.into(),
    })?;
    text.push('\n');
    crate::atomic::write_bytes(&path, text.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_point_wraps_to_degrees() {
        let p = SurfacePoint::from_kernel([-core::f64::consts::FRAC_PI_2, 0.01]);
        assert!((p.theta_deg - 270.0).abs() < 1e-12);
        assert_eq!(p.z_m, 0.01);
    }
}
