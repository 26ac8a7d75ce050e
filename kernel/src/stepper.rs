//! The engine-cycle stepper: one implicit time step of film, contact and
//! load balance, with the history a step needs and an explicit commit.
//!
//! In the spirit of rapier's pipeline, a [`Stepper`] owns only scratch and
//! history; the [`crate::bearing::Bearing`] is immutable and the caller owns
//! the state ([`StepState`]: the film fields and the journal position).
//!
//! ```text
//! stepper.start(&bearing, supplies, &elastic, &mut state, &mut damage)?; // initial film: history level 1
//! loop {
//!     let report = stepper.step(&bearing, &inputs, &mut state)?;   // solve, state updated
//!     stepper.commit(&bearing, &state, &mut damage);                // history shifts, damage observes
//! }
//! ```
//!
//! A step solves, at the new time, the discrete film problem of
//! [`crate::film`] with the storage term of the chosen [`Integrator`]
//!
//! ```text
//! backward Euler:  ∂m/∂τ ≈ (m_{n+1} − m_n)/Δτ
//! BDF2 (ω = Δτ_n/Δτ_{n−1}):
//!     ∂m/∂τ ≈ [(1 + 2ω)/(1 + ω) m_{n+1} − (1 + ω) m_n + ω²/(1 + ω) m_{n−1}]/Δτ
//! ```
//!
//! for the liquid content `m = θ_f H_T` (the squeeze term comes from the
//! change of the gap with the journal position, PHYSICS §2), together with
//! the load balance for a prescribed load ([`crate::coupled`]). BDF2 takes
//! its first step with backward Euler (one history level only). The step
//! ratio `ω` makes BDF2 exact for quadratics on uneven steps, so the caller
//! may halve a step that fails and go on.
//!
//! `ω_ref` is fixed for the stepper (the crank speed, say): the
//! dimensionless fields stay comparable from step to step, so the previous
//! step is a good warm start.
//!
//! **The start of a step** (from the second commit on) is the linear
//! extrapolation of the last two commits, `y = y_n + ω (y_n − y_{n−1})`
//! with the step ratio `ω`: the journal position (the last position if the
//! extrapolation reaches too near the wall), and the film node by node in
//! the unknown that is nonzero at both commits, cut at 0: the pressure
//! where the film was full at both (`r = 0`), the void fraction where it
//! was cavitated at both (`P = 0`); a node whose pair changed between the
//! commits (the cavitation boundary passed it) keeps its last values.
//! Every node keeps one of `P`, `r` at zero, so the start satisfies the
//! pair conditions and its active set is the last commit's: the film moves
//! with the position instead of lagging one step behind it. If the solve
//! from it fails, the step is solved once more from the last commit's film
//! (at the same predicted position), the start of a step without the film
//! prediction, before the step reports its error: near the wall an
//! extrapolated film can send the journal's first Newton steps into it
//! (a 4° cycle at ε ≈ 0.95 stalled there and was halved, where the
//! committed film's start converged). (An
//! extrapolation of both fields, clamped at 0, left nodes with `P > 0` and
//! `r > 0` near the moving boundary, whose min steps overshot: on a 4°
//! cycle it took 2.6× the Newton iterations.)
//!
//! With a compliance ([`StepInputs::elastic`]) every step is the partitioned
//! iteration of [`crate::elastic`]; the state's deflection is its start
//! (the last step's) and its result. The storage term sees the deformed gap,
//! so the squeeze of the deforming bore is in the mass balance.
//!
//! A failed step puts the state's pressure, void fraction, deflection and position back
//! as they were at the last commit (the gap and contact pressure are
//! refilled by the next solve), so the caller can retry, for example with a
//! shorter step.
//! The observer of `start` and `commit` (a [`crate::damage::Damage`], or
//! `()` for none) sees the initial film and every committed step
//! ([`crate::damage::CommittedStep`]); a failed or replaced step is never
//! observed.
//!
//! Nothing here allocates: the stepper carves all it needs from the
//! [`Memory`] given to [`Stepper::new`] ([`Stepper::memory`] says how much).

use crate::bearing::{
    Bearing, Equilibrium, FilmRequest, FilmState, OperatingPoint, SteadySolution, SupplySpec,
};
use crate::coupled::{CoupledReport, norm2};
use crate::damage::{CommittedStep, Scales, StepObserver};
use crate::elastic::{Elastic, ModalState};
use crate::error::{InputField, KernelError};
use crate::film::{TimeTerm, liquid_content};
use crate::memory::{MemReq, Memory};
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst};
use crate::supply::{Supplies, SupplyRegion};

/// Time integration of the film's storage term (`cycle.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Backward Euler: first order, L-stable.
    BackwardEuler,
    /// Variable-step BDF2: second order, L-stable; first step backward Euler.
    #[default]
    Bdf2,
}

/// What a step prescribes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepTarget<T> {
    /// The bearing load (force of film and asperities on the bore), N, rod frame.
    Load([T; 2]),
    /// The journal displacement, m, rod frame.
    Displacement([T; 2]),
}

/// The inputs of one step, SI.
#[derive(Debug, Clone, Copy)]
pub struct StepInputs<'a, T> {
    /// Load or displacement at the end of the step.
    pub target: StepTarget<T>,
    /// Journal speed relative to the bore `ω_rel` at the end of the step, rad/s.
    pub journal_speed: T,
    /// Step length, s.
    pub dt: T,
    /// Supply regions at the end of the step (a crankpin hole moves every step).
    pub supplies: &'a [SupplySpec<T>],
    /// Compliance and gap offset (inertia deformation, bore shape) at the
    /// end of the step ([`crate::elastic`]; [`Elastic::RIGID`] for none).
    pub elastic: Elastic<'a, T>,
}

/// The caller-owned state of a bearing in time: film fields and journal position.
#[derive(Debug)]
pub struct StepState<'a, T> {
    /// The film fields (dimensionless pressure, void fraction, gap; asperity pressure, Pa).
    pub film: FilmState<'a, T>,
    /// Journal displacement, m, rod frame.
    pub displacement: [T; 2],
}

/// What a step reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport<T> {
    /// The film integrals at the end of the step (SI).
    pub solution: SteadySolution<T>,
    /// The solver's counts and the load residual.
    pub balance: CoupledReport<T>,
}

/// A successful step waiting for its commit.
#[derive(Debug, Clone)]
struct Pending<T> {
    dt: T,
    x: [T; 2],
    /// Journal speed relative to the bore, rad/s.
    journal_speed: T,
    /// The step's supply regions (dimensionless), for the observer.
    supplies: Supplies<T>,
}

/// The time stepper (module docs).
#[derive(Debug)]
pub struct Stepper<'m, T> {
    integrator: Integrator,
    reference_speed: T,
    /// Liquid content `θ_f H_T` at the last two commits.
    content: &'m mut [T],
    content_prev: &'m mut [T],
    /// The history term `m_hist` of the step being solved.
    history: &'m mut [T],
    /// Film fields at the last commit (restored after a failed step).
    saved_pressure: &'m mut [T],
    saved_void: &'m mut [T],
    saved_deflection: &'m mut [T],
    /// Film fields at the commit before the last (the film predictor).
    older_pressure: &'m mut [T],
    older_void: &'m mut [T],
    /// Positions `x = e/c` at the last two commits, and the last step, dimensionless.
    x_now: [T; 2],
    x_prev: [T; 2],
    dt_prev: T,
    /// History levels available: 0 before `start`, then 1, then 2.
    levels: u8,
    pending: Option<Pending<T>>,
    /// Amplitudes and Jacobian of a modal compliance, kept across steps.
    modal: Option<ModalState<'m, T>>,
    memory: Memory<'m, T>,
}

/// Scalars per node the stepper keeps besides the bearing's memory.
const PER_NODE: usize = 8;

impl<'m, T: Real> Stepper<'m, T> {
    /// Memory a stepper needs for `bearing` with rigid surfaces: its history
    /// (`6 N`) and the bearing's solve memory.
    pub fn memory<C: CavitationModel<T>, A: AsperityModel<T>>(
        bearing: &Bearing<T, C, A>,
    ) -> MemReq {
        Self::memory_with(bearing, &Elastic::RIGID)
    }

    /// Memory a stepper needs for `bearing` with steps of elastic inputs
    /// like `elastic` (the same compliance; [`Bearing::memory_with`]).
    pub fn memory_with<C: CavitationModel<T>, A: AsperityModel<T>>(
        bearing: &Bearing<T, C, A>,
        elastic: &Elastic<'_, T>,
    ) -> MemReq {
        let m = elastic.compliance.modes();
        let modal = if m > 0 {
            ModalState::<T>::memory(m)
        } else {
            MemReq::default()
        };
        MemReq::reals(PER_NODE * bearing.grid().len())
            .and(modal)
            .and(bearing.memory_with(elastic))
    }

    /// A stepper for `bearing` with reference speed `reference_speed`
    /// (rad/s, positive; fixed for the run) on `memory` (at least
    /// [`Stepper::memory`]; [`Stepper::memory_with`] for elastic steps).
    ///
    /// # Errors
    /// [`InputField::Speed`] for a bad reference speed;
    /// [`KernelError::BufferTooSmall`] when `memory` is short of [`Stepper::memory`].
    pub fn new<C: CavitationModel<T>, A: AsperityModel<T>>(
        bearing: &Bearing<T, C, A>,
        integrator: Integrator,
        reference_speed: T,
        mut memory: Memory<'m, T>,
    ) -> Result<Self, KernelError> {
        if !(reference_speed > T::zero() && reference_speed.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Speed,
            });
        }
        memory.check(Self::memory(bearing))?;
        let n = bearing.grid().len();
        Ok(Self {
            integrator,
            reference_speed,
            content: memory.take_reals(n)?,
            content_prev: memory.take_reals(n)?,
            history: memory.take_reals(n)?,
            saved_pressure: memory.take_reals(n)?,
            saved_void: memory.take_reals(n)?,
            saved_deflection: memory.take_reals(n)?,
            older_pressure: memory.take_reals(n)?,
            older_void: memory.take_reals(n)?,
            x_now: [T::zero(); 2],
            x_prev: [T::zero(); 2],
            dt_prev: T::zero(),
            levels: 0,
            pending: None,
            modal: None,
            memory,
        })
    }

    /// The operating point of a step at journal speed `omega` (rad/s).
    fn operating_point(&self, omega: T) -> OperatingPoint<T> {
        OperatingPoint {
            journal_speed: omega,
            reference_speed: self.reference_speed,
        }
    }

    /// Takes `state` as the initial condition: the film fields as they are
    /// (e.g. a flooded film, or a steady solution) at `state.displacement`,
    /// with supplies `supplies` and the state's deflection plus the offset
    /// of `elastic` there; fills the gap and the contact pressure and
    /// commits it as history level 1; `observer` sees it as the initial film.
    ///
    /// # Errors
    /// Buffer errors, a bad supply or elastic input, an observer made for
    /// another grid ([`InputField::Damage`]), or a displacement at the wall.
    pub fn start<C: CavitationModel<T>, A: AsperityModel<T>>(
        &mut self,
        bearing: &Bearing<T, C, A>,
        supplies: &[SupplySpec<T>],
        elastic: &Elastic<'_, T>,
        state: &mut StepState<'_, T>,
        observer: &mut impl StepObserver<T>,
    ) -> Result<(), KernelError> {
        bearing.check_state(&state.film)?;
        elastic.validate(bearing.grid().len())?;
        observer.validate(bearing.grid().len())?;
        let m = elastic.compliance.modes();
        match &self.modal {
            Some(modal) if modal.amplitudes().len() != m => {
                return Err(KernelError::InvalidInput {
                    field: InputField::Compliance,
                });
            }
            None if m > 0 => self.modal = Some(ModalState::new(m, &mut self.memory)?),
            _ => {}
        }
        if let Some(modal) = &mut self.modal {
            // The amplitudes of the state's deflection start the history.
            let n = bearing.grid().len();
            modal.fit(
                &elastic.compliance,
                &state.film.deflection[..n],
                self.memory.reborrow(),
            )?;
        }
        let op = self.operating_point(T::zero());
        let regions = bearing.supplies_of(&op, supplies)?;
        let x = bearing.border_of(state.displacement);
        bearing.fill_film_gap(&op, &regions, elastic, x, &mut state.film, &mut self.memory)?;
        self.x_now = x;
        self.x_prev = x;
        self.levels = 1;
        self.pending = None;
        self.save(bearing, state);
        observer.start(&self.committed(bearing, state, &regions, T::zero(), T::zero()));
        Ok(())
    }

    /// Solves one step to the end of `inputs.dt`; on success `state` holds
    /// the new film and position (call [`Stepper::commit`] to accept them).
    /// On failure `state` is back at the last commit.
    ///
    /// # Errors
    /// [`InputField::TimeStep`] before [`Stepper::start`] or for a bad step,
    /// [`InputField::Speed`], [`InputField::Load`], supply errors, and the
    /// film and load-balance errors (`NotConverged`, `FilmCollapse`, …).
    pub fn step<C: CavitationModel<T>, A: AsperityModel<T>>(
        &mut self,
        bearing: &Bearing<T, C, A>,
        inputs: &StepInputs<'_, T>,
        state: &mut StepState<'_, T>,
    ) -> Result<StepReport<T>, KernelError> {
        // A new step replaces any uncommitted one.
        self.pending = None;
        let dt = inputs.dt * self.reference_speed;
        if self.levels == 0 || !(dt > T::zero() && dt.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::TimeStep,
            });
        }
        let op = self.operating_point(inputs.journal_speed);
        op.validate()?;
        let regions = bearing.supplies_of(&op, inputs.supplies)?;
        let lead = self.prepare_history(dt);
        let (x, load) = match inputs.target {
            StepTarget::Load(w) => {
                // A cycle may pass through zero load: only finiteness is required.
                if !(w[0].is_finite() && w[1].is_finite()) {
                    return Err(KernelError::InvalidInput {
                        field: InputField::Load,
                    });
                }
                (self.predicted_position(dt), Some(w))
            }
            StepTarget::Displacement(e) => (bearing.border_of(e), None),
        };
        let request = FilmRequest {
            op: &op,
            supplies: &regions,
            time: TimeTerm::Transient {
                dt,
                lead,
                history: self.history,
            },
            x,
            load,
            // From the second step on the fields are the last converged step's.
            warm: self.levels >= 2,
            interpolated: false,
        };
        if inputs.elastic.compliance.modes()
            != self.modal.as_ref().map_or(0, |m| m.amplitudes().len())
        {
            return Err(KernelError::InvalidInput {
                field: InputField::Compliance,
            });
        }
        // The step ratio of the extrapolations, from the second commit on.
        let ratio = (self.levels >= 2).then(|| dt / self.dt_prev);
        if let Some(modal) = &mut self.modal {
            modal.predict(ratio.unwrap_or(T::zero()));
        }
        if let Some(w) = ratio {
            self.predict_film(w, state);
        }
        let mut result = bearing.solve_film(
            &request,
            &inputs.elastic,
            self.modal.as_mut(),
            &mut state.film,
            &mut self.memory,
        );
        if let (Err(_), Some(w)) = (&result, ratio) {
            // The solve from the extrapolated film failed: once more from
            // the last commit's (module docs, "The start of a step").
            let saved = (
                &*self.saved_pressure,
                &*self.saved_void,
                &*self.saved_deflection,
            );
            put_back(saved, self.modal.as_mut(), state);
            if let Some(modal) = &mut self.modal {
                modal.predict(w);
            }
            result = bearing.solve_film(
                &request,
                &inputs.elastic,
                self.modal.as_mut(),
                &mut state.film,
                &mut self.memory,
            );
        }
        match result {
            Ok(Equilibrium { solution, balance }) => {
                state.displacement = solution.displacement;
                self.pending = Some(Pending {
                    dt,
                    x: bearing.border_of(solution.displacement),
                    journal_speed: inputs.journal_speed,
                    supplies: regions,
                });
                Ok(StepReport { solution, balance })
            }
            Err(e) => {
                self.restore(bearing, state);
                Err(e)
            }
        }
    }

    /// Accepts the last successful step: the history moves one step on and
    /// `observer` sees the step. Does nothing if there is no successful step
    /// since the last commit.
    pub fn commit<C: CavitationModel<T>, A: AsperityModel<T>>(
        &mut self,
        bearing: &Bearing<T, C, A>,
        state: &StepState<'_, T>,
        observer: &mut impl StepObserver<T>,
    ) {
        let Some(done) = self.pending.take() else {
            return;
        };
        observer.commit(&self.committed(
            bearing,
            state,
            &done.supplies,
            done.journal_speed * bearing.radius(),
            done.dt / self.reference_speed,
        ));
        core::mem::swap(&mut self.content, &mut self.content_prev);
        core::mem::swap(&mut self.saved_pressure, &mut self.older_pressure);
        core::mem::swap(&mut self.saved_void, &mut self.older_void);
        self.save(bearing, state);
        if let Some(modal) = &mut self.modal {
            modal.commit();
        }
        self.x_prev = self.x_now;
        self.x_now = done.x;
        self.dt_prev = done.dt;
        self.levels = 2;
    }

    /// The state's film as an observer sees it, with supply regions
    /// `supplies`, after a step of `dt` (s) at sliding speed `sliding_speed` (m/s).
    fn committed<'s, C: CavitationModel<T>, A: AsperityModel<T>>(
        &self,
        bearing: &'s Bearing<T, C, A>,
        state: &'s StepState<'_, T>,
        supplies: &'s [SupplyRegion<T>],
        sliding_speed: T,
        dt: T,
    ) -> CommittedStep<'s, T> {
        let n = bearing.grid().len();
        let f = &state.film;
        CommittedStep {
            grid: bearing.grid(),
            gap: &f.gap[..n],
            void_fraction: &f.void_fraction[..n],
            pressure: &f.pressure[..n],
            asperity_pressure: &f.asperity_pressure[..n],
            supplies,
            scales: Scales {
                clearance: bearing.clearance(),
                radius: bearing.radius(),
                pressure: bearing.pressure_scale(&self.operating_point(T::zero())),
            },
            sliding_speed,
            dt,
        }
    }

    /// History levels available (0 before [`Stepper::start`], 1 after it, 2
    /// after the first commit).
    pub fn levels(&self) -> u8 {
        self.levels
    }

    /// Writes `m_hist` for a step of dimensionless length `dt` and returns
    /// the lead coefficient `a₀` (module docs).
    fn prepare_history(&mut self, dt: T) -> T {
        if self.integrator == Integrator::BackwardEuler || self.levels < 2 {
            self.history.copy_from_slice(self.content);
            return T::one();
        }
        let w = dt / self.dt_prev;
        let one = T::one();
        let (a1, a2) = (one + w, w * w / (one + w));
        for ((h, m), m_prev) in self
            .history
            .iter_mut()
            .zip(self.content.iter())
            .zip(self.content_prev.iter())
        {
            *h = a1 * *m - a2 * *m_prev;
        }
        (one + w + w) / (one + w)
    }

    /// Start guess of a load step: the linear extrapolation of the last two
    /// positions (the last position if that reaches too near the wall).
    fn predicted_position(&self, dt: T) -> [T; 2] {
        if self.levels < 2 {
            return self.x_now;
        }
        let w = dt / self.dt_prev;
        let guess = [
            self.x_now[0] + w * (self.x_now[0] - self.x_prev[0]),
            self.x_now[1] + w * (self.x_now[1] - self.x_prev[1]),
        ];
        let limit = (T::one() + norm2(self.x_now)) * cst(0.5);
        if norm2(guess) < limit {
            guess
        } else {
            self.x_now
        }
    }

    /// Writes the start of a step's film into `state` (module docs, "The
    /// start of a step"): from the last two commits, with step ratio `w`.
    fn predict_film(&self, w: T, state: &mut StepState<'_, T>) {
        let n = self.saved_pressure.len();
        let f = &mut state.film;
        let committed = self.saved_pressure.iter().zip(self.saved_void.iter());
        let older = self.older_pressure.iter().zip(self.older_void.iter());
        for ((p, r), ((&p1, &r1), (&p0, &r0))) in f.pressure[..n]
            .iter_mut()
            .zip(f.void_fraction[..n].iter_mut())
            .zip(committed.zip(older))
        {
            (*p, *r) = predicted_pair(w, (p1, r1), (p0, r0));
        }
    }

    /// Saves the state's film as the committed one, and its content as `m_n`.
    fn save<C: CavitationModel<T>, A: AsperityModel<T>>(
        &mut self,
        bearing: &Bearing<T, C, A>,
        state: &StepState<'_, T>,
    ) {
        let n = bearing.grid().len();
        let f = &state.film;
        self.saved_pressure.copy_from_slice(&f.pressure[..n]);
        self.saved_void.copy_from_slice(&f.void_fraction[..n]);
        self.saved_deflection.copy_from_slice(&f.deflection[..n]);
        liquid_content(
            bearing.average_flow().as_ref(),
            &f.gap[..n],
            &f.void_fraction[..n],
            self.content,
        );
    }

    /// Puts the committed film and position back into `state`.
    fn restore<C: CavitationModel<T>, A: AsperityModel<T>>(
        &mut self,
        bearing: &Bearing<T, C, A>,
        state: &mut StepState<'_, T>,
    ) {
        let saved = (
            &*self.saved_pressure,
            &*self.saved_void,
            &*self.saved_deflection,
        );
        put_back(saved, self.modal.as_mut(), state);
        state.displacement = bearing.displacement_of(self.x_now);
    }
}

/// Puts the committed pressure, void fraction and deflection `saved` back
/// into `state`, and the modal amplitudes `modal` at their commit (a free
/// function: the retry of a step calls it while its request borrows the
/// stepper's history).
fn put_back<T: Real>(
    (pressure, void, deflection): (&[T], &[T], &[T]),
    modal: Option<&mut ModalState<'_, T>>,
    state: &mut StepState<'_, T>,
) {
    let n = pressure.len();
    state.film.pressure[..n].copy_from_slice(pressure);
    state.film.void_fraction[..n].copy_from_slice(void);
    state.film.deflection[..n].copy_from_slice(deflection);
    if let Some(modal) = modal {
        modal.restore();
    }
}

/// The start `(P, r)` of one node (module docs, "The start of a step") from
/// its values at the last two commits, `now` and `before`, with step ratio `w`.
fn predicted_pair<T: Real>(w: T, now: (T, T), before: (T, T)) -> (T, T) {
    let zero = T::zero();
    let extrapolate = |a: T, b: T| (a + w * (a - b)).max(zero);
    let ((p1, r1), (p0, r0)) = (now, before);
    if p1 > zero && p0 > zero && r1 == zero && r0 == zero {
        (extrapolate(p1, p0), zero)
    } else if r1 > zero && r0 > zero && p1 == zero && p0 == zero {
        (zero, extrapolate(r1, r0))
    } else {
        now
    }
}

#[cfg(test)]
mod tests {
    use super::predicted_pair;

    #[test]
    fn the_film_start_extrapolates_within_a_pair_and_keeps_it() {
        // Full at both commits: the pressure extrapolates, r stays 0.
        assert_eq!(predicted_pair(0.5, (3.0, 0.0), (2.0, 0.0)), (3.5, 0.0));
        // Cavitated at both: the void fraction extrapolates, cut at 0.
        assert_eq!(predicted_pair(1.0, (0.0, 0.5), (0.0, 0.25)), (0.0, 0.75));
        assert_eq!(predicted_pair(2.0, (0.0, 0.1), (0.0, 0.3)), (0.0, 0.0));
        // Falling pressure is cut at 0, not carried below it.
        assert_eq!(predicted_pair(1.0, (1.0, 0.0), (4.0, 0.0)), (0.0, 0.0));
        // The boundary passed the node: its last values, both ways.
        assert_eq!(predicted_pair(1.0, (0.0, 0.2), (1.5, 0.0)), (0.0, 0.2));
        assert_eq!(predicted_pair(1.0, (1.5, 0.0), (0.0, 0.2)), (1.5, 0.0));
        // Every start keeps a pair value at zero.
        for (now, before) in [((2.0, 0.0), (1.0, 0.0)), ((0.0, 0.4), (0.0, 0.5))] {
            let (p, r): (f64, f64) = predicted_pair(1.0, now, before);
            assert!(p.min(r) == 0.0 && p >= 0.0 && r >= 0.0);
        }
    }
}
