//! One engine cycle of the coarse case on caller buffers, as the harness
//! runs a cycle (`harness/src/cycle.rs`) with `cycle.max_cycles = 1`.
//!
//! The journal starts at the bore centre with a flooded film (pressure 0,
//! void fraction 0, gap 1). Per step `φ → φ + Δφ` (Δφ = 2°): the load and
//! `ω_rel` at the end angle ([`case::load_at`]), the crankpin hole moved to
//! `θ_h0 + φ + β(φ)`, `Δt = Δφ/ω`, one implicit BDF2 step of film, contact
//! and load balance ([`Stepper::step`]), committed. A step that fails is
//! retried as two half steps, down to [`case::MAX_STEP_HALVINGS`] levels,
//! then the run stops with the crank angle and the kernel's error.
//!
//! The figures are those of `summary.json`: MOFT, the smallest minimum film
//! of the cycle's steps, and POFP, the largest film pressure, each with the
//! crank angle of the first step where it occurs.

use bigend_kernel::KernelError;
use bigend_kernel::bearing::FilmState;
use bigend_kernel::elastic::Elastic;
use bigend_kernel::memory::Memory;
use bigend_kernel::scalar::{Real, cst, from_usize, to_f64};
use bigend_kernel::stepper::{StepInputs, StepReport, StepState, StepTarget, Stepper};

use crate::case::{self, CoarseBearing};

/// The buffers of a run: the five film fields and the stepper's memory, in
/// one value that a microcontroller places in a `static` and the host in a
/// `Box`.
#[derive(Debug, Clone)]
pub struct Buffers<T> {
    fields: [T; 5 * case::NODES],
    reals: [T; case::REALS],
    indices: [usize; case::INDICES],
    flags: [u8; case::FLAGS],
}

impl<T: Copy> Buffers<T> {
    /// Buffers with every scalar `zero` (const: for a `static`).
    pub const fn filled(zero: T) -> Self {
        Self {
            fields: [zero; 5 * case::NODES],
            reals: [zero; case::REALS],
            indices: [0; case::INDICES],
            flags: [0; case::FLAGS],
        }
    }

    /// The film fields and the memory, for [`run`].
    pub fn split(&mut self) -> (FilmState<'_, T>, Memory<'_, T>) {
        let n = case::NODES;
        let (pressure, rest) = self.fields.split_at_mut(n);
        let (void_fraction, rest) = rest.split_at_mut(n);
        let (gap, rest) = rest.split_at_mut(n);
        let (asperity_pressure, deflection) = rest.split_at_mut(n);
        (
            FilmState {
                pressure,
                void_fraction,
                gap,
                asperity_pressure,
                deflection,
            },
            Memory::new(&mut self.reals, &mut self.indices, &mut self.flags),
        )
    }
}

/// What one committed step of the cycle reports to the caller's hook.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord<T> {
    /// Index of the step in the cycle, from 0.
    pub index: usize,
    /// Crank angle at the end of the step, degrees.
    pub crank_deg: T,
    /// Minimum film thickness, m.
    pub min_film: T,
    /// Peak film pressure, Pa.
    pub max_pressure: T,
    /// Eccentricity ratio `|e|/c_op`.
    pub eccentricity_ratio: T,
    /// Film Newton iterations of the step (over its half steps).
    pub iterations: u32,
}

/// The figures of a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures<T> {
    /// Minimum oil film thickness over the cycle (MOFT), m.
    pub moft: T,
    /// Crank angle of the MOFT (the first step on ties), degrees.
    pub moft_crank_deg: T,
    /// Peak oil film pressure over the cycle (POFP), Pa.
    pub pofp: T,
    /// Crank angle of the POFP (the first step on ties), degrees.
    pub pofp_crank_deg: T,
    /// Largest eccentricity ratio of the cycle.
    pub max_eccentricity_ratio: T,
    /// Largest asperity contact pressure of the cycle, Pa.
    pub max_asperity_pressure: T,
    /// Film Newton iterations over the cycle.
    pub newton_iterations: u32,
    /// Steps retried as two half steps.
    pub step_halvings: u32,
}

impl<T: Real> Figures<T> {
    /// The figures in f64 (exact: every f32 is an f64), for comparisons.
    pub fn to_f64(&self) -> Figures<f64> {
        Figures {
            moft: to_f64(self.moft),
            moft_crank_deg: to_f64(self.moft_crank_deg),
            pofp: to_f64(self.pofp),
            pofp_crank_deg: to_f64(self.pofp_crank_deg),
            max_eccentricity_ratio: to_f64(self.max_eccentricity_ratio),
            max_asperity_pressure: to_f64(self.max_asperity_pressure),
            newton_iterations: self.newton_iterations,
            step_halvings: self.step_halvings,
        }
    }
}

/// A cycle that stopped: the crank angle (degrees) at the end of the step
/// that still failed after its halvings, or 0 for a failure before the
/// first step, and the kernel's error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure<T> {
    /// Crank angle at the end of the failed step, degrees.
    pub crank_deg: T,
    /// The error of the last attempt.
    pub error: KernelError,
}

/// Runs one engine cycle of the coarse case on `film` (each field
/// [`case::NODES`] long; overwritten with the flooded start) and `memory`
/// (at least [`case::REALS`], [`case::INDICES`], [`case::FLAGS`]; both from
/// [`Buffers::split`], or the caller's own), calling
/// `on_step` after every committed step; allocates nothing.
///
/// # Errors
/// [`Failure`]: buffer errors before the first step, or the step that still
/// failed after [`case::MAX_STEP_HALVINGS`] halvings.
pub fn run<T: Real>(
    film: FilmState<'_, T>,
    memory: Memory<'_, T>,
    mut on_step: impl FnMut(&StepRecord<T>),
) -> Result<Figures<T>, Failure<T>> {
    let at_start = |error| Failure {
        crank_deg: T::zero(),
        error,
    };
    let bearing = case::bearing::<T>().map_err(at_start)?;
    let omega = case::crank::<T>().crank_speed;
    let mut stepper = Stepper::new(&bearing, case::INTEGRATOR, omega, memory).map_err(at_start)?;
    film.pressure.fill(T::zero());
    film.void_fraction.fill(T::zero());
    film.gap.fill(T::one());
    film.asperity_pressure.fill(T::zero());
    film.deflection.fill(T::zero());
    let mut state = StepState {
        film,
        displacement: [T::zero(); 2],
    };
    stepper
        .start(
            &bearing,
            &[case::supply_at(T::zero())],
            &Elastic::RIGID,
            &mut state,
            &mut (),
        )
        .map_err(at_start)?;
    let mut drive = Drive {
        bearing: &bearing,
        omega,
        halvings: 0,
    };
    // Before the first step: every figure of it wins (strictly smaller
    // film, larger pressure: the first step on ties).
    let infinite = T::one() / T::zero();
    let mut f = Figures {
        moft: infinite,
        moft_crank_deg: T::zero(),
        pofp: -infinite,
        pofp_crank_deg: T::zero(),
        max_eccentricity_ratio: T::zero(),
        max_asperity_pressure: T::zero(),
        newton_iterations: 0,
        step_halvings: 0,
    };
    let step = cst::<T>(case::STEP_DEG);
    for index in 0..case::STEPS {
        let (from, to) = (
            from_usize::<T>(index) * step,
            from_usize::<T>(index + 1) * step,
        );
        let mut iterations = 0;
        let report = drive
            .advance(&mut stepper, &mut state, from, to, 0, &mut iterations)
            .map_err(|error| Failure {
                crank_deg: to,
                error,
            })?;
        let s = &report.solution;
        if s.min_film < f.moft {
            (f.moft, f.moft_crank_deg) = (s.min_film, to);
        }
        if s.max_pressure > f.pofp {
            (f.pofp, f.pofp_crank_deg) = (s.max_pressure, to);
        }
        f.max_eccentricity_ratio = f.max_eccentricity_ratio.max(s.eccentricity_ratio);
        f.max_asperity_pressure = f.max_asperity_pressure.max(s.max_asperity_pressure);
        f.newton_iterations = f.newton_iterations.saturating_add(iterations);
        f.step_halvings = drive.halvings;
        on_step(&StepRecord {
            index,
            crank_deg: to,
            min_film: s.min_film,
            max_pressure: s.max_pressure,
            eccentricity_ratio: s.eccentricity_ratio,
            iterations,
        });
    }
    Ok(f)
}

/// The stepper's world: the bearing, the crank speed, the halvings so far.
struct Drive<'a, T> {
    bearing: &'a CoarseBearing<T>,
    omega: T,
    halvings: u32,
}

impl<T: Real> Drive<'_, T> {
    /// Steps from crank angle `from` to `to` (degrees), halving on failure,
    /// and commits; adds the film iterations to `iterations`.
    fn advance(
        &mut self,
        stepper: &mut Stepper<'_, T>,
        state: &mut StepState<'_, T>,
        from: T,
        to: T,
        depth: u32,
        iterations: &mut u32,
    ) -> Result<StepReport<T>, KernelError> {
        let (load, journal_speed) = case::load_at(to);
        let supplies = [case::supply_at(to)];
        let inputs = StepInputs {
            target: StepTarget::Load(load),
            journal_speed,
            dt: case::radians(to - from) / self.omega,
            supplies: &supplies,
            elastic: Elastic::RIGID,
        };
        match stepper.step(self.bearing, &inputs, state) {
            Ok(report) => {
                stepper.commit(self.bearing, state, &mut ());
                *iterations = iterations.saturating_add(report.balance.film_iterations);
                Ok(report)
            }
            Err(_) if depth < case::MAX_STEP_HALVINGS => {
                self.halvings += 1;
                let mid = cst::<T>(0.5) * (from + to);
                self.advance(stepper, state, from, mid, depth + 1, iterations)?;
                self.advance(stepper, state, mid, to, depth + 1, iterations)
            }
            Err(e) => Err(e),
        }
    }
}
