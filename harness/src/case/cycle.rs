//! The inputs of a `cycle` case (`case.kind = "cycle"`): `[engine]`,
//! `[load]` and `[cycle]`, validated into a [`CycleInput`] that gives the
//! runner the bearing load, the relative speed and the crankpin hole angle at
//! any crank angle (`PHYSICS.md` §4).

use std::path::{Path, PathBuf};

use bigend_kernel::kinematics::CrankSlider;
pub use bigend_kernel::stepper::Integrator;

use super::checks::{count, non_negative, positive, required};
use super::curve::{CYCLE_DEG, CurveIssue, CycleCurve, Table, read_table};
use super::files::DataFiles;
use super::issue::{CaseIssue, fmt_number};
use super::plugins::parse_choice;
use super::raw::{RawCycle, RawEngine, RawLoad};

/// Largest number of crank-angle steps per cycle (`720 / cycle.step_deg`).
pub const MAX_STEPS_PER_CYCLE: usize = 720_000;
/// Largest `cycle.max_step_halvings`.
pub const MAX_STEP_HALVINGS: u32 = 30;
/// Largest `cycle.max_cycles`.
pub const MAX_CYCLES: u32 = 10_000;
/// Relative tolerance of "`step_deg` divides 720".
const DIVIDES_TOLERANCE: f64 = 1e-9;

/// Header of a cylinder-pressure CSV.
pub const PRESSURE_COLUMNS: [&str; 2] = ["crank_deg", "pressure_pa"];
/// Header of a load-diagram CSV (an optional fourth column
/// [`OMEGA_REL_COLUMN`] may follow).
pub const DIAGRAM_COLUMNS: [&str; 3] = ["crank_deg", "wx_n", "wy_n"];
/// Optional fourth column of a load diagram: `ω_rel`, rad/s.
pub const OMEGA_REL_COLUMN: &str = "omega_rel_rad_s";

/// The time integrators (`cycle.integrator`) with their case-file names.
pub const INTEGRATORS: [(Integrator, &str); 2] = [
    (Integrator::Bdf2, "bdf2"),
    (Integrator::BackwardEuler, "backward-euler"),
];

/// The case-file name of integrator `i`.
pub fn integrator_name(i: Integrator) -> &'static str {
    match i {
        Integrator::Bdf2 => "bdf2",
        Integrator::BackwardEuler => "backward-euler",
    }
}

/// The engine (`[engine]`), SI units except the speed; optional keys are
/// `None` where the case leaves them out (allowed only where the load does
/// not need them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineInput {
    /// Crank speed, rev/min (> 0).
    pub speed_rpm: f64,
    /// Crank radius `R_c`, m.
    pub crank_radius: Option<f64>,
    /// Rod length `L_r`, m (longer than the crank radius).
    pub rod_length: Option<f64>,
    /// Piston diameter `B`, m.
    pub piston_diameter: Option<f64>,
    /// Reciprocating mass `m_rec`, kg.
    pub reciprocating_mass: Option<f64>,
    /// Rotating mass `m_rot`, kg.
    pub rotating_mass: Option<f64>,
}

impl EngineInput {
    /// Crank angular speed `ω = 2π n/60`, rad/s.
    pub fn omega(&self) -> f64 {
        self.speed_rpm * core::f64::consts::TAU / 60.0
    }

    /// The whole crank-slider mechanism, when every key of it is given
    /// (always in a cylinder-pressure case).
    pub fn crank_slider(&self) -> Option<CrankSlider<f64>> {
        Some(CrankSlider {
            crank_radius: self.crank_radius?,
            rod_length: self.rod_length?,
            piston_diameter: self.piston_diameter?,
            reciprocating_mass: self.reciprocating_mass?,
            rotating_mass: self.rotating_mass?,
            crank_speed: self.omega(),
        })
    }

    /// The mechanism for its kinematics only (rod angle, relative speed, hole
    /// angle), when the crank radius and rod length are given.
    fn rod_kinematics(&self) -> Option<CrankSlider<f64>> {
        Some(self.kinematics_with(self.crank_radius?, self.rod_length?))
    }

    /// The mechanism with crank radius `crank_radius` and rod length
    /// `rod_length`, for its kinematics: the piston diameter and masses,
    /// which do not enter the kinematics, are zero where not given.
    fn kinematics_with(&self, crank_radius: f64, rod_length: f64) -> CrankSlider<f64> {
        CrankSlider {
            crank_radius,
            rod_length,
            piston_diameter: self.piston_diameter.unwrap_or(0.0),
            reciprocating_mass: self.reciprocating_mass.unwrap_or(0.0),
            rotating_mass: self.rotating_mass.unwrap_or(0.0),
            crank_speed: self.omega(),
        }
    }
}

/// Where the relative speed `ω_rel` of a load diagram comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RelativeSpeed {
    /// The diagram's own `omega_rel_rad_s` column, rad/s.
    Column(CycleCurve<1>),
    /// The crank-slider kinematics `ω + β̇` (crank radius and rod length
    /// given; the masses and piston diameter do not enter).
    Kinematics(CrankSlider<f64>),
}

/// The bearing load of a cycle case (`[load]`).
#[derive(Debug, Clone, PartialEq)]
pub enum LoadInput {
    /// A cylinder-pressure curve and the two-mass model of the mechanism.
    CylinderPressure {
        /// The CSV file, as resolved against the case file's folder.
        file: PathBuf,
        /// Cylinder pressure (relative to the crankcase), Pa.
        pressure: CycleCurve<1>,
        /// The crank-slider mechanism (from `[engine]`).
        crank: CrankSlider<f64>,
    },
    /// A load diagram `W(φ)` in the rod frame.
    Diagram {
        /// The CSV file, as resolved against the case file's folder.
        file: PathBuf,
        /// Bearing load `[W_x, W_y]` (force of the film on the bore, rod
        /// frame), N.
        load: CycleCurve<2>,
        /// The relative speed.
        omega_rel: RelativeSpeed,
    },
}

impl LoadInput {
    /// The case key of the load (`load.cylinder_pressure` or `load.diagram`).
    pub fn key(&self) -> &'static str {
        match self {
            Self::CylinderPressure { .. } => "load.cylinder_pressure",
            Self::Diagram { .. } => "load.diagram",
        }
    }
}

/// A validated cycle case: engine, load and time-stepping settings.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleInput {
    /// The engine.
    pub engine: EngineInput,
    /// The bearing load.
    pub load: LoadInput,
    /// Crank-angle step, degrees (divides 720).
    pub step_deg: f64,
    /// Steps per 720° cycle, `720 / step_deg`.
    pub steps_per_cycle: usize,
    /// Time integrator.
    pub integrator: Integrator,
    /// Periodicity tolerance: largest `|e(φ) − e(φ − 720°)| / c` between
    /// consecutive cycles at which the cycle counts as periodic.
    pub periodicity_tolerance: f64,
    /// Largest number of cycles to run (≥ 1).
    pub max_cycles: u32,
    /// Retries with halved steps when a step fails.
    pub max_step_halvings: u32,
    /// Archard wear fed back into the bore profile (`cycle.wear_update`), if asked for.
    pub wear_update: Option<WearUpdate>,
    /// Crank angle of the void-fraction map (`cycle.void_map_crank_deg`,
    /// degrees in `(0, 720]`); `None`: the crank angle of the MOFT.
    pub void_map_crank_deg: Option<f64>,
}

/// Largest `cycle.wear_update.updates`.
pub const MAX_WEAR_UPDATES: u32 = 1000;

/// Archard wear of the running surface fed back into the gap
/// (`cycle.wear_update`): after a periodic cycle, its wear map times
/// `cycles_per_update` deepens the bore, and the cycle runs to periodicity
/// again on the worn bore, `updates` times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearUpdate {
    /// Updates of the bore profile (≥ 1).
    pub updates: u32,
    /// Engine cycles one update stands for (> 0).
    pub cycles_per_update: f64,
}

impl CycleInput {
    /// Crank angular speed `ω`, rad/s.
    pub fn omega(&self) -> f64 {
        self.engine.omega()
    }

    /// The crank-slider mechanism of the engine, when `[engine]` gives all
    /// of it (always with `load.cylinder_pressure`).
    pub fn crank_slider(&self) -> Option<CrankSlider<f64>> {
        self.engine.crank_slider()
    }

    /// Bearing load `W` (rod frame, force of the film on the bore, N) and
    /// relative speed `ω_rel` (rad/s) at crank angle `crank_deg` (any angle:
    /// the curves are periodic over 720°): from the cylinder pressure and the
    /// two-mass model, or from the load diagram with its `ω_rel` column or
    /// the kinematics.
    pub fn load_at(&self, crank_deg: f64) -> ([f64; 2], f64) {
        let phi = crank_deg.to_radians();
        match &self.load {
            LoadInput::CylinderPressure {
                pressure, crank, ..
            } => (
                crank.bearing_load(phi, pressure.at(crank_deg)[0]),
                crank.relative_speed(phi),
            ),
            LoadInput::Diagram {
                load, omega_rel, ..
            } => {
                let w = match omega_rel {
                    RelativeSpeed::Column(c) => c.at(crank_deg)[0],
                    RelativeSpeed::Kinematics(k) => k.relative_speed(phi),
                };
                (load.at(crank_deg), w)
            }
        }
    }

    /// Bore-frame angle (rad, in `[0, 2π)`) of a crankpin oil hole at
    /// crank-fixed angle `theta_h0_rad` at crank angle `crank_deg`:
    /// `θ_h0 + φ + β(φ)`. `None` without the crank radius and rod length
    /// (a case with a crankpin hole always has them).
    pub fn crankpin_hole_angle(&self, theta_h0_rad: f64, crank_deg: f64) -> Option<f64> {
        self.engine
            .rod_kinematics()
            .map(|k| k.oil_hole_angle(theta_h0_rad, crank_deg.to_radians()))
    }
}

/// Validates the cycle tables; `crankpin_hole` is the index of the first
/// crankpin-hole supply, if any (it needs the crank radius and rod length);
/// CSV paths are resolved against `dir` and read from `files`.
pub(super) fn validate_cycle(
    engine: Option<RawEngine>,
    load: Option<RawLoad>,
    cycle: Option<RawCycle>,
    crankpin_hole: Option<usize>,
    dir: &Path,
    files: &dyn DataFiles,
) -> Result<CycleInput, CaseIssue> {
    let for_cycle = |t: &str| CaseIssue::new(t, "missing required table (case.kind = \"cycle\")");
    let engine = engine.ok_or_else(|| for_cycle("engine"))?;
    let load = load.ok_or_else(|| for_cycle("load"))?;
    let engine = validate_engine(engine)?;

    // What needs which engine key.
    let need = |key: &str, v: Option<f64>, why: &str| {
        v.ok_or_else(|| CaseIssue::new(key, format!("missing required key ({why})")))
    };
    if let Some(i) = crankpin_hole {
        let why = format!("for the crankpin hole supply[{i}]");
        need("engine.crank_radius", engine.crank_radius, &why)?;
        need("engine.rod_length", engine.rod_length, &why)?;
    }
    let load = match (load.cylinder_pressure, load.diagram) {
        (Some(_), Some(_)) => {
            return Err(CaseIssue::new(
                "load.diagram",
                "cannot be given together with load.cylinder_pressure (give exactly one)",
            ));
        }
        (None, None) => {
            return Err(CaseIssue::new(
                "load",
                "needs exactly one of cylinder_pressure (a CSV of crank_deg,pressure_pa) and \
                 diagram (a CSV of crank_deg,wx_n,wy_n[,omega_rel_rad_s])",
            ));
        }
        (Some(path), None) => {
            let key = "load.cylinder_pressure";
            let why = "with load.cylinder_pressure";
            let crank = CrankSlider {
                crank_radius: need("engine.crank_radius", engine.crank_radius, why)?,
                rod_length: need("engine.rod_length", engine.rod_length, why)?,
                piston_diameter: need("engine.piston_diameter", engine.piston_diameter, why)?,
                reciprocating_mass: need(
                    "engine.reciprocating_mass",
                    engine.reciprocating_mass,
                    why,
                )?,
                rotating_mass: need("engine.rotating_mass", engine.rotating_mass, why)?,
                crank_speed: engine.omega(),
            };
            let file = dir.join(path);
            let Table { rows, lines, .. } = read_csv(key, &file, files, &PRESSURE_COLUMNS, None)?;
            let issue = |e: CurveIssue| CaseIssue::new(key, e.in_file(&file));
            if let Some((row, &line)) = rows.iter().zip(&lines).find(|(r, _)| r[1] < 0.0) {
                return Err(issue(CurveIssue {
                    line: Some(line),
                    message: format!(
                        "pressure_pa must be non-negative (relative to the crankcase), got {}",
                        fmt_number(row[1])
                    ),
                }));
            }
            let pressure = CycleCurve::new(rows.iter().map(|r| (r[0], [r[1]])).collect(), &lines)
                .map_err(issue)?;
            LoadInput::CylinderPressure {
                file,
                pressure,
                crank,
            }
        }
        (None, Some(path)) => {
            let key = "load.diagram";
            let file = dir.join(path);
            let Table {
                rows,
                lines,
                has_optional: has_omega,
            } = read_csv(key, &file, files, &DIAGRAM_COLUMNS, Some(OMEGA_REL_COLUMN))?;
            let issue = |e: CurveIssue| CaseIssue::new(key, e.in_file(&file));
            let load = CycleCurve::new(rows.iter().map(|r| (r[0], [r[1], r[2]])).collect(), &lines)
                .map_err(issue)?;
            let omega_rel = if has_omega {
                RelativeSpeed::Column(
                    CycleCurve::new(rows.iter().map(|r| (r[0], [r[3]])).collect(), &lines)
                        .map_err(issue)?,
                )
            } else {
                let why = "with a load.diagram without an omega_rel_rad_s column";
                RelativeSpeed::Kinematics(engine.kinematics_with(
                    need("engine.crank_radius", engine.crank_radius, why)?,
                    need("engine.rod_length", engine.rod_length, why)?,
                ))
            };
            LoadInput::Diagram {
                file,
                load,
                omega_rel,
            }
        }
    };

    let c = cycle.ok_or_else(|| for_cycle("cycle"))?;
    let step_deg = positive("cycle.step_deg", required("cycle.step_deg", c.step_deg)?)?;
    let steps = (CYCLE_DEG / step_deg).round();
    if !(steps >= 1.0 && (steps * step_deg - CYCLE_DEG).abs() <= DIVIDES_TOLERANCE * CYCLE_DEG) {
        return Err(CaseIssue::new(
            "cycle.step_deg",
            format!(
                "must divide the 720° cycle into a whole number of steps, got {} (720/step = {})",
                fmt_number(step_deg),
                fmt_number(CYCLE_DEG / step_deg)
            ),
        ));
    }
    // steps ≥ 1 and finite here; the cap keeps the conversion exact.
    if steps > MAX_STEPS_PER_CYCLE as f64 {
        return Err(CaseIssue::new(
            "cycle.step_deg",
            format!(
                "at most {MAX_STEPS_PER_CYCLE} steps per cycle (step ≥ {}°), got {}",
                fmt_number(CYCLE_DEG / MAX_STEPS_PER_CYCLE as f64),
                fmt_number(step_deg)
            ),
        ));
    }
    let steps_per_cycle = steps as usize;
    let integrator = match c.integrator {
        None => Integrator::Bdf2,
        Some(name) => parse_choice(&INTEGRATORS, "integrator", &name)
            .map_err(|message| CaseIssue::new("cycle.integrator", message))?,
    };
    let periodicity_tolerance = positive(
        "cycle.periodicity_tolerance",
        c.periodicity_tolerance.unwrap_or(1e-3),
    )?;
    let small = |key: &str, v: Option<i64>, default: u32, min: u32, max: u32| {
        v.map_or(Ok(default), |v| {
            count(key, v, min as usize, max as usize).map(|n| n as u32)
        })
    };
    let max_cycles = small("cycle.max_cycles", c.max_cycles, 10, 1, MAX_CYCLES)?;
    let max_step_halvings = small(
        "cycle.max_step_halvings",
        c.max_step_halvings,
        4,
        0,
        MAX_STEP_HALVINGS,
    )?;
    let wear_update = c
        .wear_update
        .map(|w| -> Result<WearUpdate, CaseIssue> {
            Ok(WearUpdate {
                updates: small(
                    "cycle.wear_update.updates",
                    Some(required("cycle.wear_update.updates", w.updates)?),
                    1,
                    1,
                    MAX_WEAR_UPDATES,
                )?,
                cycles_per_update: positive(
                    "cycle.wear_update.cycles_per_update",
                    required("cycle.wear_update.cycles_per_update", w.cycles_per_update)?,
                )?,
            })
        })
        .transpose()?;
    let void_map_crank_deg = c
        .void_map_crank_deg
        .map(|deg| {
            let deg = super::checks::finite("cycle.void_map_crank_deg", deg)?;
            if deg > 0.0 && deg <= CYCLE_DEG {
                Ok(deg)
            } else {
                Err(CaseIssue::new(
                    "cycle.void_map_crank_deg",
                    format!(
                        "must be in (0, 720] (a crank angle of the cycle), got {}",
                        fmt_number(deg)
                    ),
                ))
            }
        })
        .transpose()?;
    Ok(CycleInput {
        engine,
        load,
        step_deg,
        steps_per_cycle,
        integrator,
        periodicity_tolerance,
        max_cycles,
        max_step_halvings,
        wear_update,
        void_map_crank_deg,
    })
}

fn validate_engine(e: RawEngine) -> Result<EngineInput, CaseIssue> {
    let speed_rpm = positive(
        "engine.speed_rpm",
        required("engine.speed_rpm", e.speed_rpm)?,
    )?;
    let opt = |key: &str, v: Option<f64>, check: fn(&str, f64) -> Result<f64, CaseIssue>| {
        v.map(|v| check(key, v)).transpose()
    };
    let out = EngineInput {
        speed_rpm,
        crank_radius: opt("engine.crank_radius", e.crank_radius, positive)?,
        rod_length: opt("engine.rod_length", e.rod_length, positive)?,
        piston_diameter: opt("engine.piston_diameter", e.piston_diameter, positive)?,
        reciprocating_mass: opt(
            "engine.reciprocating_mass",
            e.reciprocating_mass,
            non_negative,
        )?,
        rotating_mass: opt("engine.rotating_mass", e.rotating_mass, non_negative)?,
    };
    match (out.crank_radius, out.rod_length) {
        (Some(r), Some(l)) if r >= l => Err(CaseIssue::new(
            "engine.rod_length",
            format!(
                "must be longer than engine.crank_radius = {} (rod ratio λ = R_c/L_r < 1), got {}",
                fmt_number(r),
                fmt_number(l)
            ),
        )),
        (Some(_), None) => Err(CaseIssue::new(
            "engine.rod_length",
            "missing required key (given together with engine.crank_radius)",
        )),
        (None, Some(_)) => Err(CaseIssue::new(
            "engine.crank_radius",
            "missing required key (given together with engine.rod_length)",
        )),
        _ => Ok(out),
    }
}

/// Reads the CSV `file` named by `key` from `files` and parses it.
fn read_csv(
    key: &str,
    file: &Path,
    files: &dyn DataFiles,
    columns: &[&str],
    optional: Option<&str>,
) -> Result<Table, CaseIssue> {
    let text = files
        .read(file)
        .map_err(|e| CaseIssue::new(key, format!("{}: cannot read: {e}", file.display())))?;
    read_table(&text, columns, optional).map_err(|e| CaseIssue::new(key, e.in_file(file)))
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use super::*;
    use crate::case::tests::{BASE, issue_at};
    use crate::case::{Case, SupplyKind};

    /// The valid cycle case shared with the `bigend` command-line tests.
    const CYCLE: &str = include_str!("../../tests/data/cycle-case.toml");

    fn data() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
    }

    fn load(text: &str) -> Result<Case, CaseIssue> {
        Case::from_toml_in(text, &data())
    }

    fn with(from: &str, to: &str) -> String {
        assert!(CYCLE.contains(from), "{from}");
        CYCLE.replacen(from, to, 1)
    }

    /// The issue of the cycle case `text`, at `key` with `msg` in its message.
    fn cycle_issue(text: &str, key: &str, msg: &str) {
        let e = load(text).unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(e.message.contains(msg), "{e} does not contain {msg:?}");
    }

    #[test]
    fn cycle_case_parses_with_defaults() {
        let c = load(CYCLE).unwrap();
        assert_eq!(c.kind, crate::case::CaseKind::Cycle);
        assert!(c.steady.is_none());
        let cy = c.cycle.unwrap();
        assert_eq!(cy.steps_per_cycle, 720);
        assert_eq!(cy.integrator, Integrator::Bdf2);
        assert_eq!(cy.periodicity_tolerance, 1e-3);
        assert_eq!((cy.max_cycles, cy.max_step_halvings), (10, 4));
        assert_eq!(cy.load.key(), "load.cylinder_pressure");
        assert!(matches!(
            c.supplies[0].kind,
            SupplyKind::CrankpinHole {
                z: 0.0,
                diameter: 0.004
            }
        ));
        // Firing TDC: the gas force of 5 MPa on ∅90 mm and the inertia; the
        // same two-mass formula as the kernel, so to rounding (1e-12).
        let k = cy.crank_slider().unwrap();
        let (w, omega_rel) = cy.load_at(360.0);
        let expected = k.bearing_load(core::f64::consts::TAU, 5e6);
        assert!((w[0] - expected[0]).abs() < 1e-12 * expected[0].abs());
        // ω(1 + λ) at TDC: closed form, to rounding (1e-9 rad/s on 900).
        assert!((omega_rel - cy.omega() * (1.0 + 0.04 / 0.14)).abs() < 1e-9);
        // Halfway between the samples at 360° (5 MPa) and 540° (0).
        let (w, _) = cy.load_at(450.0 + 720.0);
        // (1e-9: 450° + 720° wraps with rounding in the angle.)
        let expected = k.bearing_load(450f64.to_radians(), 2.5e6);
        assert!(
            (w[0] - expected[0]).abs() < 1e-9 * expected[0].abs(),
            "{w:?}"
        );
        // The hole: θ_h0 at dead centres (β = 0), wrapped.
        let t = cy.crankpin_hole_angle(90f64.to_radians(), 360.0).unwrap();
        assert!((t - 90f64.to_radians()).abs() < 1e-12, "{t}");
    }

    #[test]
    fn every_cycle_key_parses() {
        let t = with(
            "step_deg = 1.0",
            "step_deg = 0.5\nintegrator = \"backward-euler\"\nperiodicity_tolerance = 1e-4\n\
             max_cycles = 3\nmax_step_halvings = 0",
        );
        let cy = load(&t).unwrap().cycle.unwrap();
        assert_eq!(cy.steps_per_cycle, 1440);
        assert_eq!(cy.integrator, Integrator::BackwardEuler);
        assert_eq!(cy.periodicity_tolerance, 1e-4);
        assert_eq!((cy.max_cycles, cy.max_step_halvings), (3, 0));
    }

    #[test]
    fn load_diagram_with_and_without_omega_rel() {
        let t = with(
            "cylinder_pressure = \"cycle-pressure.csv\"",
            "diagram = \"cycle-diagram.csv\"",
        );
        let cy = load(&t).unwrap().cycle.unwrap();
        // Exact at a sample, linear between, wrapping from 360° to 720° ≡ 0°.
        assert_eq!(cy.load_at(360.0), ([4000.0, 100.0], 700.0));
        assert_eq!(cy.load_at(180.0), ([1500.0, 50.0], 700.0));
        assert_eq!(cy.load_at(540.0), ([1500.0, 50.0], 700.0));
        // Without the column: ω_rel from the kinematics, which needs the crank.
        let dir = std::env::temp_dir().join(format!("bigend-cycle-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("d.csv"), "crank_deg,wx_n,wy_n\n0,-1,0\n360,4,0\n").unwrap();
        let t = with(
            "cylinder_pressure = \"cycle-pressure.csv\"",
            "diagram = \"d.csv\"",
        );
        let cy = Case::from_toml_in(&t, &dir).unwrap().cycle.unwrap();
        let (w, omega_rel) = cy.load_at(0.0);
        assert_eq!(w, [-1.0, 0.0]);
        assert!((omega_rel - cy.omega() * (1.0 + 0.04 / 0.14)).abs() < 1e-9);
        let t = t
            .replacen("crank_radius = 0.04\n", "", 1)
            .replacen("rod_length = 0.14\n", "", 1)
            .replacen("kind = \"crankpin-hole\"", "kind = \"hole\"", 1);
        let e = Case::from_toml_in(&t, &dir).unwrap_err();
        assert_eq!(e.key, "engine.crank_radius", "{e}");
        assert!(
            e.message.contains("without an omega_rel_rad_s column"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn cycle_errors_name_the_key() {
        cycle_issue(
            &with(
                "cylinder_pressure = \"cycle-pressure.csv\"",
                "cylinder_pressure = \"cycle-pressure.csv\"\ndiagram = \"cycle-diagram.csv\"",
            ),
            "load.diagram",
            "cannot be given together",
        );
        cycle_issue(
            &with("cylinder_pressure = \"cycle-pressure.csv\"", ""),
            "load",
            "needs exactly one of",
        );
        cycle_issue(
            &with("piston_diameter = 0.09\n", ""),
            "engine.piston_diameter",
            "missing required key (with load.cylinder_pressure)",
        );
        cycle_issue(
            &with("rod_length = 0.14\n", ""),
            "engine.rod_length",
            "given together with engine.crank_radius",
        );
        cycle_issue(
            &with("crank_radius = 0.04", "crank_radius = 0.0"),
            "engine.crank_radius",
            "must be positive",
        );
        cycle_issue(
            &with("speed_rpm = 6000.0\n", ""),
            "engine.speed_rpm",
            "missing required key",
        );
        cycle_issue(
            &with("[cycle]\nstep_deg = 1.0\n", ""),
            "cycle",
            "missing required table",
        );
        cycle_issue(
            &with("step_deg = 1.0", "step_deg = 1.0\nintegrator = \"rk4\""),
            "cycle.integrator",
            "unknown integrator \"rk4\" (known: bdf2, backward-euler)",
        );
        cycle_issue(
            &with("step_deg = 1.0", "step_deg = 1.0\nmax_cycles = 0"),
            "cycle.max_cycles",
            "at least 1",
        );
        cycle_issue(
            &with("step_deg = 1.0", "step_deg = 1.0\nmax_step_halvings = 31"),
            "cycle.max_step_halvings",
            "at most 30",
        );
        cycle_issue(
            &with("step_deg = 1.0", "step_deg = 1e-4"),
            "cycle.step_deg",
            "at most 720000 steps",
        );
        cycle_issue(
            &with(
                "step_deg = 1.0",
                "step_deg = 1.0\nperiodicity_tolerance = 0.0",
            ),
            "cycle.periodicity_tolerance",
            "must be positive",
        );
        cycle_issue(
            &with("[engine]", "[engine]\nstroke = 0.08"),
            "engine.stroke",
            "unknown key",
        );
        // A crankpin hole needs the crank, also with a diagram that has ω_rel.
        let t = with(
            "cylinder_pressure = \"cycle-pressure.csv\"",
            "diagram = \"cycle-diagram.csv\"",
        )
        .replacen("crank_radius = 0.04\n", "", 1)
        .replacen("rod_length = 0.14\n", "", 1);
        cycle_issue(
            &t,
            "engine.crank_radius",
            "missing required key (for the crankpin hole supply[0])",
        );
    }

    #[test]
    fn steady_and_cycle_tables_do_not_mix() {
        issue_at(
            &format!("{BASE}[engine]\nspeed_rpm = 1000.0\n"),
            "engine",
            "only applies to case.kind = \"cycle\"",
        );
        issue_at(
            &format!("{BASE}[cycle]\nstep_deg = 1.0\n"),
            "cycle",
            "only applies to case.kind = \"cycle\"",
        );
        issue_at(
            &BASE.replacen(
                "kind = \"axial-groove\"",
                "kind = \"crankpin-hole\"\ndiameter = 0.004",
                1,
            ),
            "supply[0].kind",
            "only applies to case.kind = \"cycle\"",
        );
    }
}
