//! Running a cycle case: the engine cycle stepped crank angle by crank
//! angle with the kernel's [`Stepper`], until the journal orbit repeats.
//!
//! Per step (`cycle.step_deg`), at the end crank angle φ: the bearing load
//! and `ω_rel` from the case ([`CycleInput::load_at`]), the crankpin holes
//! moved to `θ_h0 + φ + β(φ)`, `Δt = Δφ/ω`, and one implicit step of film,
//! contact and load balance. A step that fails is retried as two half steps,
//! down to `cycle.max_step_halvings` levels; then the run stops, and so it
//! does after the step it is solving when Ctrl-C is pressed
//! ([`crate::interrupt`]): the outcome keeps the steps of the last cycle so
//! far and says how it ended ([`Ending`]; [`CycleOutcome::stop_error`] names
//! the crank angle, the iterations and the residual).
//!
//! The run starts with the journal at the bore centre and a flooded film
//! and repeats cycles until the largest change of the journal position at
//! the same crank angle between two consecutive cycles is below
//! `cycle.periodicity_tolerance · c` (or `cycle.max_cycles` is reached).
//! The time series, the cycle-averaged pressure maps and the damage maps
//! ([`crate::damage`]) are those of the last cycle.
//!
//! **Wear update** (`cycle.wear_update`): once the cycle is periodic (or
//! `cycle.max_cycles` cycles of the stage have run), the Archard wear map
//! of the last cycle times `cycles_per_update` is added to the worn depth,
//! which deepens the bore (a gap offset, like an imported bore shape), and
//! a new stage of cycles runs on the worn bore; after `updates` updates the
//! last stage's cycle is the result, and `damage.csv` gets the worn depth
//! (`worn_m`). `ω_ref` is the crank speed for the whole run.

use core::time::Duration;
use std::io::IsTerminal as _;
use std::path::Path;
use std::time::Instant;

use crate::damage::{DamageMap, DamageRun, MapGrid, WEAR_MAP, WORN_MAP};
use crate::elastic::{self, ElasticData};
use crate::vtk::Frame;
use bigend_kernel::KernelError;
use bigend_kernel::bearing::{Bearing, FilmState, SupplySpec};
use bigend_kernel::models::{AsperityModel, CavitationModel};
use bigend_kernel::stepper::{StepInputs, StepReport, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;
use serde::Serialize;

use crate::case::{
    Asperity, Case, Cavitation, CycleInput, FlowFactorModel, GridSize, Linear, SupplyKind,
};

use crate::error::Error;
use crate::setup::{self, CavitationJob, Contact};
use crate::solve::{SolveError, check_memory, elastic_memory};
use bigend_kernel::memory::MemReq;

/// One row of `timeseries.csv`: the state at the end of one crank-angle step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleRow {
    /// Crank angle, degrees in `(0, 720]`.
    pub crank_deg: f64,
    /// Bearing load, rod frame, N.
    pub wx_n: f64,
    /// Bearing load, rod frame, N.
    pub wy_n: f64,
    /// Journal displacement, rod frame, m.
    pub ex_m: f64,
    /// Journal displacement, rod frame, m.
    pub ey_m: f64,
    /// `|e|/c_op`.
    pub eccentricity_ratio: f64,
    /// Minimum film thickness, m.
    pub min_film_m: f64,
    /// Its shell angle, degrees.
    pub min_film_angle_deg: f64,
    /// Peak film pressure, Pa.
    pub max_pressure_pa: f64,
    /// Its shell angle, degrees.
    pub max_pressure_angle_deg: f64,
    /// Peak asperity contact pressure, Pa.
    pub max_asperity_pressure_pa: f64,
    /// Share of the load carried by asperity contact.
    pub asperity_load_share: f64,
    /// Friction power, W.
    pub friction_power_w: f64,
    /// Side leakage, m³/s.
    pub side_flow_m3s: f64,
    /// Net supply inflow, m³/s.
    pub supply_flow_m3s: f64,
    /// Cavitated area fraction.
    pub cavitated_fraction: f64,
    /// Film iterations of the step (Newton iterations or sweeps, over its sub-steps).
    pub newton_iterations: u32,
    /// Largest elastic deflection `max δ` at the end of the step, m (0 when rigid).
    pub max_deflection_m: f64,
}

impl CycleRow {
    /// The column names of `timeseries.csv`: the fields, in order.
    pub const COLUMNS: [&'static str; 18] = [
        "crank_deg",
        "wx_n",
        "wy_n",
        "ex_m",
        "ey_m",
        "eccentricity_ratio",
        "min_film_m",
        "min_film_angle_deg",
        "max_pressure_pa",
        "max_pressure_angle_deg",
        "max_asperity_pressure_pa",
        "asperity_load_share",
        "friction_power_w",
        "side_flow_m3s",
        "supply_flow_m3s",
        "cavitated_fraction",
        "newton_iterations",
        "max_deflection_m",
    ];
}

/// Cycle-averaged pressure maps on the film grid (last cycle), Pa.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureMaps {
    /// Shell angle of each node column, degrees.
    pub theta_deg: Vec<f64>,
    /// Axial position of each node row, m.
    pub z_m: Vec<f64>,
    /// Mean film pressure per node (axial fastest), Pa.
    pub film: Vec<f64>,
    /// Mean asperity pressure per node, Pa.
    pub asperity: Vec<f64>,
}

/// A field on the film grid at one crank angle.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshot {
    /// Crank angle at the end of the step, degrees.
    pub crank_deg: f64,
    /// One value per node (axial fastest).
    pub values: Vec<f64>,
}

/// Film fields of the last cycle at the crank angles engineers look at.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshots {
    /// Film pressure (Pa) at the step of the peak film pressure (POFP; the first on ties).
    pub peak_pressure: Snapshot,
    /// Void fraction at `cycle.void_map_crank_deg`, or else at the step of the MOFT.
    pub void_fraction: Snapshot,
    /// The smallest minimum film so far (the MOFT's step when no angle is given).
    min_film: f64,
    /// The largest peak film pressure so far, Pa.
    peak_pa: f64,
}

impl Snapshots {
    /// Forgets the fields: a new cycle starts.
    fn clear(&mut self) {
        *self = Self::default();
    }

    /// Takes the film `film` (pressure scale `p_ref`) of the step `row`
    /// where it is one to keep.
    fn observe(
        &mut self,
        row: &CycleRow,
        void_at: Option<f64>,
        film: &FilmState<'_, f64>,
        p_ref: f64,
    ) {
        let first = self.peak_pressure.values.is_empty();
        if first || row.max_pressure_pa > self.peak_pa {
            self.peak_pa = row.max_pressure_pa;
            self.peak_pressure = Snapshot {
                crank_deg: row.crank_deg,
                values: film.pressure.iter().map(|p| p * p_ref).collect(),
            };
        }
        let take_void = match void_at {
            // The step that ends nearest the chosen angle (halved steps are not rows).
            Some(deg) => {
                first || (row.crank_deg - deg).abs() < (self.void_fraction.crank_deg - deg).abs()
            }
            None => first || row.min_film_m < self.min_film,
        };
        if take_void {
            self.void_fraction = Snapshot {
                crank_deg: row.crank_deg,
                values: film.void_fraction.to_vec(),
            };
        }
        if first || row.min_film_m < self.min_film {
            self.min_film = row.min_film_m;
        }
    }
}

impl PressureMaps {
    /// The node positions of the maps.
    pub fn grid(&self) -> MapGrid<'_> {
        MapGrid {
            theta_deg: &self.theta_deg,
            z_m: &self.z_m,
        }
    }
}

/// A solved cycle case.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleOutcome {
    /// The grid solved on.
    pub grid: GridSize,
    /// The formulation used.
    pub cavitation: Cavitation,
    /// The linear solver of the complementarity Newton (`None` for p-θ).
    pub linear: Option<Linear>,
    /// The asperity model used.
    pub asperity: Asperity,
    /// The average-flow model used.
    pub flow_factors: FlowFactorModel,
    /// Operating radial clearance, m.
    pub clearance: f64,
    /// The last cycle, one row per step.
    pub rows: Vec<CycleRow>,
    /// Cycle-averaged pressure maps of the last cycle.
    pub maps: PressureMaps,
    /// The damage maps of the last cycle (`model.damage`; empty without).
    pub damage: Vec<DamageMap>,
    /// Film fields at two crank angles of the last cycle.
    pub snapshots: Snapshots,
    /// The film of every step of the last cycle (when asked for, `--vtk`).
    pub frames: Vec<Frame>,
    /// Cycles run.
    pub cycles_run: u32,
    /// Largest `|e(φ) − e(φ − 720°)|/c` between the last two cycles (infinite after one cycle).
    pub periodicity_error: f64,
    /// Whether the periodicity tolerance was met (in the last stage).
    pub periodic: bool,
    /// Wear updates of the bore made (`cycle.wear_update`; 0 without).
    pub wear_updates: u32,
    /// Film iterations over all steps of all cycles.
    pub total_newton_iterations: u64,
    /// Film-Jacobian factorisations over all steps of all cycles.
    pub total_factorizations: u64,
    /// GMRES iterations over all steps of all cycles.
    pub total_krylov_iterations: u64,
    /// Film solves over all steps (1 per step for the monolithic balance).
    pub total_film_solves: u64,
    /// Steps retried as two half steps.
    pub step_halvings: u32,
    /// Compliance model (`elastic.model`).
    pub elastic: &'static str,
    /// Modes of a modal compliance (0 otherwise).
    pub elastic_modes: usize,
    /// Elastic (partitioned) iterations over all steps (0 when rigid).
    pub total_elastic_iterations: u64,
    /// Wall time of setup and all cycles.
    pub wall_time: Duration,
    /// How the run ended; the last cycle is complete only for [`Ending::Complete`].
    pub ending: Ending,
}

/// Where a cycle run failed: a step that still failed after its halvings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFailure {
    /// Crank angle at the end of the failed step, degrees.
    pub crank_deg: f64,
    /// The cycle it belongs to (1-based, counted over all stages).
    pub cycle: u32,
    /// The solver's error of the last attempt.
    pub error: KernelError,
}

/// How a cycle run ended. A run that did not complete keeps the steps of
/// its last cycle up to the last committed one: the time series, maps and
/// summary describe them, marked by [`CycleSummary::status`](crate::cycle_report::CycleSummary::status).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ending {
    /// It ran its cycles: periodic, or `cycle.max_cycles` reached.
    Complete,
    /// A step failed after its halvings.
    Failed(StepFailure),
    /// Stopped on request ([`crate::interrupt`]) after the step ending at
    /// `crank_deg` of cycle `cycle`.
    Interrupted {
        /// Crank angle at the end of the last committed step, degrees.
        crank_deg: f64,
        /// The cycle it belongs to.
        cycle: u32,
    },
}

impl CycleOutcome {
    /// The error to report for a run that did not complete (`None` when it
    /// did), naming the case file `file`; `context` as in [`run_cycle`].
    pub fn stop_error(&self, file: &Path, context: &str) -> Option<Error> {
        match self.ending {
            Ending::Complete => None,
            Ending::Failed(f) => Some(Error::Solve {
                file: file.to_path_buf(),
                key: "cycle".into(),
                context: format!(
                    " at crank angle {:.3}° (cycle {}){context}",
                    f.crank_deg, f.cycle
                ),
                source: SolveError::Kernel(f.error),
            }),
            Ending::Interrupted { crank_deg, cycle } => Some(Error::Interrupted {
                file: file.to_path_buf(),
                crank_deg,
                cycle,
                context: context.to_owned(),
            }),
        }
    }
}

/// Solves the cycle case `case` on `grid` with its formulations (one match
/// level per plug-in axis, as [`crate::solve`]). A step that fails, or a
/// stop request, ends the run with the steps so far: see
/// [`CycleOutcome::ending`] and [`CycleOutcome::stop_error`].
///
/// # Errors
/// [`Error::Solve`] naming the case key, for a case that cannot start.
pub fn run_cycle(
    case: &Case,
    file: &Path,
    grid: GridSize,
    context: &str,
    frames: bool,
) -> Result<CycleOutcome, Error> {
    let fail = |key: String, extra: String, source: SolveError| Error::Solve {
        file: file.to_path_buf(),
        key,
        context: format!("{extra}{context}"),
        source,
    };
    let Some(cycle) = &case.cycle else {
        return Err(fail(
            "case.kind".into(),
            String::new(),
            SolveError::NotSteady(case.kind),
        ));
    };
    let contact = Contact::of(case)
        .map_err(SolveError::from)
        .and_then(|contact| {
            setup::average_flow(case)?;
            Ok(contact)
        })
        .map_err(|e| fail("surface".into(), String::new(), e))?;
    let job = CycleJob {
        case,
        cycle,
        grid,
        contact,
        frames,
    };
    setup::with_cavitation(case, grid, job).map_err(|source| {
        fail(
            match &source {
                SolveError::Kernel(k) => setup::kernel_key(k, case),
                SolveError::TooLarge { .. } => "grid".into(),
                SolveError::Input { key, .. } => key.clone(),
                _ => "surface".into(),
            },
            String::new(),
            source,
        )
    })
}

type RunResult = Result<CycleOutcome, SolveError>;

/// A cycle run waiting for its cavitation model.
struct CycleJob<'c> {
    case: &'c Case,
    cycle: &'c CycleInput,
    grid: GridSize,
    contact: Contact,
    /// Whether to keep the film of every step of the last cycle.
    frames: bool,
}

impl CavitationJob for CycleJob<'_> {
    type Output = RunResult;

    /// The second level of the dispatch: the asperity model.
    fn run<C: CavitationModel<f64>>(self, cavitation: C) -> RunResult {
        let Self {
            case,
            cycle,
            grid,
            contact,
            frames,
        } = self;
        match contact {
            Contact::None(a) => run_with(case, cycle, grid, cavitation, a, frames),
            Contact::GreenwoodTripp(a) => run_with(case, cycle, grid, cavitation, a, frames),
            Contact::Linear(a) => run_with(case, cycle, grid, cavitation, a, frames),
        }
    }
}

/// The case's supplies, with the crank-fixed angle `θ_h0` (rad) of each
/// crankpin hole, which moves with the crank; set up once per run.
fn base_supplies(case: &Case) -> Vec<(SupplySpec<f64>, Option<f64>)> {
    case.supplies
        .iter()
        .zip(setup::supply_specs(case))
        .map(|(input, spec)| {
            let crankpin = matches!(input.kind, SupplyKind::CrankpinHole { .. });
            (spec, crankpin.then(|| input.angle_deg.to_radians()))
        })
        .collect()
}

/// The stepper's world: bearing, cycle, the case's supplies, the
/// reusable buffer of this step's supplies and the damage laws observing
/// the committed steps.
struct Drive<'a, C, A> {
    bearing: &'a Bearing<f64, C, A>,
    elastic: &'a ElasticData,
    /// The gap offset of the step being solved (bore shape, inertia
    /// deformation, worn depth).
    offset: Vec<f64>,
    /// Wear depth fed back into the bore so far (`cycle.wear_update`), m per node.
    worn: Option<Vec<f64>>,
    cycle: &'a CycleInput,
    base: Vec<(SupplySpec<f64>, Option<f64>)>,
    supplies: Vec<SupplySpec<f64>>,
    max_depth: u32,
    halvings: u32,
    damage: DamageRun,
}

impl<C, A> Drive<'_, C, A> {
    /// Writes the supplies of crank angle `crank_deg`: fixed grooves and
    /// shell holes as they are, crankpin holes moved with the crank.
    fn place_supplies(&mut self, crank_deg: f64) {
        self.supplies.clear();
        self.supplies
            .extend(self.base.iter().map(|&(spec, theta_h0)| {
                match (spec, theta_h0) {
                    (
                        SupplySpec::Hole {
                            z,
                            diameter,
                            pressure,
                            ..
                        },
                        Some(theta_h0),
                    ) => SupplySpec::Hole {
                        angle: self
                            .cycle
                            .crankpin_hole_angle(theta_h0, crank_deg)
                            .unwrap_or(theta_h0),
                        z,
                        diameter,
                        pressure,
                    },
                    (spec, _) => spec,
                }
            }));
    }
}

/// Counts of one (possibly subdivided) step.
#[derive(Debug, Clone, Copy, Default)]
struct Counts {
    iterations: u64,
    factorizations: u64,
    krylov_iterations: u64,
    film_solves: u64,
    elastic_iterations: u64,
}

impl<C: CavitationModel<f64>, A: AsperityModel<f64>> Drive<'_, C, A> {
    /// Steps from crank angle `from` to `to` (degrees), halving on failure.
    fn advance(
        &mut self,
        stepper: &mut Stepper<'_, f64>,
        state: &mut StepState<'_, f64>,
        from: f64,
        to: f64,
        depth: u32,
        counts: &mut Counts,
    ) -> Result<StepReport<f64>, KernelError> {
        let (load, omega_rel) = self.cycle.load_at(to);
        self.place_supplies(to);
        let offset = gap_offset(self.elastic, self.worn.as_deref(), to, &mut self.offset);
        let inputs = StepInputs {
            target: StepTarget::Load(load),
            journal_speed: omega_rel,
            dt: (to - from).to_radians() / self.cycle.omega(),
            supplies: &self.supplies,
            elastic: self.elastic.elastic(offset),
        };
        let result = stepper.step(self.bearing, &inputs, state);
        match result {
            Ok(report) => {
                stepper.commit(self.bearing, state, &mut self.damage);
                counts.iterations += u64::from(report.balance.film_iterations);
                counts.factorizations += u64::from(report.balance.factorizations);
                counts.krylov_iterations += u64::from(report.balance.krylov_iterations);
                counts.film_solves += u64::from(report.balance.film_solves);
                counts.elastic_iterations += u64::from(report.balance.elastic_iterations);
                Ok(report)
            }
            Err(_) if depth < self.max_depth => {
                self.halvings += 1;
                let mid = 0.5 * (from + to);
                self.advance(stepper, state, from, mid, depth + 1, counts)?;
                self.advance(stepper, state, mid, to, depth + 1, counts)
            }
            Err(e) => Err(e),
        }
    }
}

/// The gap offset at crank angle `crank_deg` in `out`: the data's offset
/// (bore shape, inertia deformation) plus the worn depth `worn`; `None`
/// without either.
fn gap_offset<'o>(
    data: &ElasticData,
    worn: Option<&[f64]>,
    crank_deg: f64,
    out: &'o mut [f64],
) -> Option<&'o [f64]> {
    let shaped = data.offset_at(crank_deg, out).is_some();
    let Some(worn) = worn else {
        return shaped.then_some(out);
    };
    if !shaped {
        out.fill(0.0);
    }
    for (o, w) in out.iter_mut().zip(worn) {
        *o += w;
    }
    Some(out)
}

fn row(crank_deg: f64, report: &StepReport<f64>, iterations: u64, deflection: &[f64]) -> CycleRow {
    let s = &report.solution;
    let asp = s.asperity_load[0].hypot(s.asperity_load[1]);
    CycleRow {
        crank_deg,
        wx_n: s.load[0],
        wy_n: s.load[1],
        ex_m: s.displacement[0],
        ey_m: s.displacement[1],
        eccentricity_ratio: s.eccentricity_ratio,
        min_film_m: s.min_film,
        min_film_angle_deg: s.min_film_at[0].to_degrees().rem_euclid(360.0),
        max_pressure_pa: s.max_pressure,
        max_pressure_angle_deg: s.max_pressure_at[0].to_degrees().rem_euclid(360.0),
        max_asperity_pressure_pa: s.max_asperity_pressure,
        asperity_load_share: if s.load_magnitude > 0.0 {
            asp / s.load_magnitude
        } else {
            0.0
        },
        friction_power_w: s.friction_power,
        side_flow_m3s: s.side_flow,
        supply_flow_m3s: s.supply_flow,
        cavitated_fraction: s.cavitated_fraction,
        newton_iterations: u32::try_from(iterations).unwrap_or(u32::MAX),
        max_deflection_m: deflection.iter().copied().fold(0.0, f64::max),
    }
}

/// Runs the cycle with cavitation model `cavitation` and asperity model `asperity`.
fn run_with<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    case: &Case,
    cycle: &CycleInput,
    grid: GridSize,
    cavitation: C,
    asperity: A,
    keep_frames: bool,
) -> RunResult {
    let start = Instant::now();
    let bearing = setup::build_bearing(case, grid, cavitation, asperity)?;
    let n = bearing.grid().len();
    let steps = cycle.steps_per_cycle;
    // Beyond the solver: the dense compliance, and with `--vtk` four fields
    // of every step of a cycle.
    let frame_bytes = if keep_frames {
        4 * 8 * steps as u128 * n as u128
    } else {
        0
    };
    let extra_bytes = elastic_memory(case, n) + frame_bytes;
    check_memory(case, grid, n, MemReq::default(), extra_bytes)?;
    let data = elastic::build(case, bearing.grid(), bearing.radius())?;
    let mut offset = vec![0.0; n];
    let worn = cycle.wear_update.map(|_| vec![0.0; n]);
    let start_offset = gap_offset(&data, worn.as_deref(), 0.0, &mut offset).map(<[f64]>::to_vec);
    let need = Stepper::memory_with(&bearing, &data.elastic(start_offset.as_deref()));
    check_memory(case, grid, n, need, extra_bytes)?;
    let mut ws = Workspace::with_memory(n, need);
    let (film, memory) = ws.split();
    let omega = cycle.omega();
    let mut stepper = Stepper::new(&bearing, cycle.integrator, omega, memory)?;
    let mut state = StepState {
        film,
        displacement: [0.0, 0.0],
    };
    let mut drive = Drive {
        bearing: &bearing,
        elastic: &data,
        offset,
        worn,
        cycle,
        base: base_supplies(case),
        supplies: Vec::new(),
        max_depth: cycle.max_step_halvings,
        halvings: 0,
        damage: DamageRun::new(&case.damage, n),
    };
    drive.place_supplies(0.0);
    stepper.start(
        &bearing,
        &drive.supplies,
        &data.elastic(start_offset.as_deref()),
        &mut state,
        &mut drive.damage,
    )?;
    let c = bearing.clearance();
    let p_ref = bearing.pressure_scale(&bigend_kernel::bearing::OperatingPoint {
        journal_speed: omega,
        reference_speed: omega,
    });
    let g = bearing.grid();
    let progress = progress_bar(steps as u64);
    let mut previous: Vec<[f64; 2]> = Vec::new();
    let mut rows = Vec::with_capacity(steps);
    let mut snapshots = Snapshots::default();
    let mut frames = Vec::new();
    let mut film_sum = vec![0.0; n];
    let mut asperity_sum = vec![0.0; n];
    let mut totals = Counts::default();
    let (mut cycles_run, mut periodicity_error) = (0u32, f64::INFINITY);
    let (mut stage_cycles, mut updates_done) = (0u32, 0u32);
    let mut ending = Ending::Complete;
    'cycles: loop {
        if stage_cycles == cycle.max_cycles || periodicity_error <= cycle.periodicity_tolerance {
            // The stage is over: feed its wear into the bore, or stop.
            match (cycle.wear_update, drive.worn.as_mut()) {
                (Some(w), Some(worn)) if updates_done < w.updates => {
                    let maps = drive.damage.maps();
                    if let Some(wear) = maps.iter().find(|m| m.name == WEAR_MAP) {
                        for (d, w_cycle) in worn.iter_mut().zip(&wear.values) {
                            *d += w_cycle * w.cycles_per_update;
                        }
                    }
                    updates_done += 1;
                    (stage_cycles, periodicity_error) = (0, f64::INFINITY);
                    previous.clear();
                }
                _ => break 'cycles,
            }
        }
        stage_cycles += 1;
        cycles_run += 1;
        if let Some(bar) = &progress {
            bar.reset();
            bar.set_message(format!("cycle {cycles_run}"));
        }
        rows.clear();
        film_sum.fill(0.0);
        asperity_sum.fill(0.0);
        drive.damage.clear_maps();
        snapshots.clear();
        frames.clear();
        for k in 0..steps {
            let from = k as f64 * cycle.step_deg;
            let to = (k + 1) as f64 * cycle.step_deg;
            let mut counts = Counts::default();
            let advanced = drive.advance(&mut stepper, &mut state, from, to, 0, &mut counts);
            let report = match advanced {
                Ok(report) => report,
                Err(error) => {
                    ending = Ending::Failed(StepFailure {
                        crank_deg: to,
                        cycle: cycles_run,
                        error,
                    });
                    break 'cycles;
                }
            };
            totals.iterations += counts.iterations;
            totals.factorizations += counts.factorizations;
            totals.krylov_iterations += counts.krylov_iterations;
            totals.film_solves += counts.film_solves;
            totals.elastic_iterations += counts.elastic_iterations;
            let r = row(to, &report, counts.iterations, state.film.deflection);
            snapshots.observe(&r, cycle.void_map_crank_deg, &state.film, p_ref);
            if keep_frames {
                let f = &state.film;
                frames.push(Frame {
                    crank_deg: to,
                    gap_m: f.gap.iter().map(|h| h * c).collect(),
                    pressure_pa: f.pressure.iter().map(|p| p * p_ref).collect(),
                    void_fraction: f.void_fraction.to_vec(),
                    asperity_pressure_pa: f.asperity_pressure.to_vec(),
                });
            }
            rows.push(r);
            for (sum, p) in film_sum.iter_mut().zip(state.film.pressure.iter()) {
                *sum += p * p_ref;
            }
            for (sum, p) in asperity_sum
                .iter_mut()
                .zip(state.film.asperity_pressure.iter())
            {
                *sum += p;
            }
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            if crate::interrupt::requested() {
                ending = Ending::Interrupted {
                    crank_deg: to,
                    cycle: cycles_run,
                };
                break 'cycles;
            }
        }
        let orbit: Vec<[f64; 2]> = rows.iter().map(|r| [r.ex_m, r.ey_m]).collect();
        if previous.len() == orbit.len() {
            periodicity_error = orbit
                .iter()
                .zip(&previous)
                .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]) / c)
                .fold(0.0, f64::max);
        }
        previous = orbit;
    }
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    // The mean over the steps run (all of the cycle's, unless it stopped early).
    let mean = |v: Vec<f64>| v.into_iter().map(|x| x / rows.len() as f64).collect();
    let maps = PressureMaps {
        theta_deg: (0..g.n_theta()).map(|i| g.theta(i).to_degrees()).collect(),
        z_m: (0..g.n_z()).map(|j| g.zeta(j) * bearing.radius()).collect(),
        film: mean(film_sum),
        asperity: mean(asperity_sum),
    };
    let mut damage = drive.damage.maps();
    if let Some(worn) = drive.worn.take() {
        damage.push(DamageMap {
            name: WORN_MAP,
            values: worn,
        });
    }
    Ok(CycleOutcome {
        grid,
        cavitation: case.cavitation,
        linear: setup::linear_solver(case, grid),
        asperity: case.asperity,
        flow_factors: case.flow_factors,
        clearance: c,
        rows,
        maps,
        damage,
        snapshots,
        frames,
        cycles_run,
        periodicity_error,
        periodic: ending == Ending::Complete && periodicity_error <= cycle.periodicity_tolerance,
        ending,
        wear_updates: updates_done,
        total_newton_iterations: totals.iterations,
        total_factorizations: totals.factorizations,
        total_krylov_iterations: totals.krylov_iterations,
        total_film_solves: totals.film_solves,
        step_halvings: drive.halvings,
        elastic: case.elastic.name(),
        elastic_modes: data.modes(),
        total_elastic_iterations: totals.elastic_iterations,
        wall_time: start.elapsed(),
    })
}

/// A per-cycle progress bar on stderr, only when stderr is a terminal.
fn progress_bar(steps: u64) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(steps);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps ({eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    Some(bar)
}
