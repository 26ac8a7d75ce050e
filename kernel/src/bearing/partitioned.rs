//! The iteration of film and elastic deflection ([`crate::elastic`]):
//! film, contact and load balance at a frozen deflection (a *pass*), then
//! the deflection of their pressures, until the two agree to the film
//! tolerance.
//!
//! * A modal compliance (`m` modes, `δ = Ψ a`): Newton on the amplitudes,
//!   `r(a) = Λ Ψᵀ f(Ψ a) − a = 0`. The `m × m` Jacobian is built by forward
//!   differences (one pass per mode, gap step [`MODAL_FD_GAP`] `c` per
//!   mode), then kept and corrected by Broyden's update after every
//!   accepted step, across the steps of a stepper too
//!   ([`crate::elastic::ModalState`]); a fresh one is built when the kept
//!   one no longer gives descent. Steps are damped by halving until the
//!   merit `Σ (w_c r_c)²` (`w_c = max |ψ_c| / c`, the gap a unit amplitude
//!   moves) decreases.
//! * A Winkler or full compliance (`N` unknowns): Anderson's acceleration
//!   of the fixed point `δ = C f(δ)` ([`crate::elastic::Anderson`]).
//!
//! Either way an extrapolated deflection whose pass fails (film collapse,
//! no convergence) is retreated from towards the last accepted one.

use super::{Bearing, Equilibrium, FilmRequest, FilmState};
use crate::coupled::CoupledReport;
use crate::elastic::{
    Anderson, Compliance, Elastic, LOCAL_STIFFNESS_EXPONENT, MAX_ELASTIC_ITERATIONS, MAX_RETREATS,
    ModalNewton, ModalState,
};
use crate::error::{KernelError, Solver};
use crate::linalg::{lu_factor_in_place, lu_solve_in_place};
use crate::memory::Memory;
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst, to_f64};

/// Forward-difference step of the modal Jacobian: the gap change of the
/// perturbed mode, over the clearance.
pub const MODAL_FD_GAP: f64 = 1e-6;

/// Damping of an accepted step below which a kept (Broyden-updated)
/// Jacobian is rebuilt before the next step.
const STALE_STEP: f64 = 0.25;

/// Film buffers of an elastic solve.
struct Scratch<'m, T> {
    /// Deflection plus offset, m.
    field: &'m mut [T],
    /// Nodal pressure `p + p_asp`, Pa (then free for other use).
    pressure: &'m mut [T],
    saved_pressure: &'m mut [T],
    saved_void: &'m mut [T],
}

impl<'m, T: Real> Scratch<'m, T> {
    fn new(n: usize, mem: &mut Memory<'m, T>) -> Result<Self, KernelError> {
        Ok(Self {
            field: mem.take_reals(n)?,
            pressure: mem.take_reals(n)?,
            saved_pressure: mem.take_reals(n)?,
            saved_void: mem.take_reals(n)?,
        })
    }

    fn save(&mut self, state: &FilmState<'_, T>) {
        let n = self.field.len();
        self.saved_pressure.copy_from_slice(&state.pressure[..n]);
        self.saved_void.copy_from_slice(&state.void_fraction[..n]);
    }

    fn restore(&self, state: &mut FilmState<'_, T>) {
        let n = self.field.len();
        state.pressure[..n].copy_from_slice(self.saved_pressure);
        state.void_fraction[..n].copy_from_slice(self.saved_void);
    }
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// Solves `request` with the compliance of `elastic`, starting from
    /// the deflection in `state` (Anderson) or the amplitudes in `modal`
    /// (modal Newton; a fresh state on `mem` when `None`). The report adds
    /// the counts of every pass; `elastic_iterations` counts the passes.
    pub(super) fn solve_partitioned(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: Option<&mut ModalState<'_, T>>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let n = self.grid.len();
        let mut scratch = Scratch::new(n, &mut mem)?;
        let m = elastic.compliance.modes();
        if m == 0 {
            return self.solve_anderson(request, elastic, &mut scratch, state, mem);
        }
        match modal {
            Some(modal) => self.solve_modal(request, elastic, modal, &mut scratch, state, mem),
            None => {
                let mut fresh = ModalState::new(m, &mut mem)?;
                self.solve_modal(request, elastic, &mut fresh, &mut scratch, state, mem)
            }
        }
    }

    /// One pass at the state's deflection: the frozen-gap solve, and the
    /// nodal pressures (Pa) in `scratch.pressure`.
    fn pass(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        scratch: &mut Scratch<'_, T>,
        state: &mut FilmState<'_, T>,
        mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let n = self.grid.len();
        elastic.gap_field(&state.deflection[..n], scratch.field);
        let pass = self.solve_frozen(request, Some(&mut *scratch.field), state, mem)?;
        let p_ref = self.pressure_scale(request.op);
        for ((p, film), contact) in scratch
            .pressure
            .iter_mut()
            .zip(state.pressure.iter())
            .zip(state.asperity_pressure.iter())
        {
            *p = *film * p_ref + *contact;
        }
        Ok(pass)
    }

    /// The Anderson iteration (module docs).
    fn solve_anderson(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        scratch: &mut Scratch<'_, T>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let n = self.grid.len();
        let image = mem.take_reals(n)?;
        let weights = mem.take_reals(n)?;
        let mut mixer = Anderson::new(n, &mut mem)?;
        let alpha: T = cst(LOCAL_STIFFNESS_EXPONENT);
        let mut request = *request;
        let inv_c = T::one() / self.clearance;
        let mut totals: Option<CoupledReport<T>> = None;
        let mut residual = T::zero();
        let mut retreats = 0;
        let mut iteration = 0;
        while iteration < MAX_ELASTIC_ITERATIONS {
            scratch.save(state);
            let pass = match self.pass(&request, elastic, scratch, state, mem.reborrow()) {
                Ok(pass) => pass,
                Err(e) if iteration > 0 && retreats < MAX_RETREATS => {
                    retreats += 1;
                    scratch.restore(state);
                    mixer.retreat(&mut state.deflection[..n]).map_err(|_| e)?;
                    continue;
                }
                Err(e) => return Err(e),
            };
            retreats = 0;
            iteration += 1;
            elastic.compliance.deflect(
                &self.grid,
                self.radius,
                scratch.pressure,
                image,
                mem.reborrow(),
            )?;
            residual = image
                .iter()
                .zip(state.deflection.iter())
                .fold(T::zero(), |m, (g, d)| m.max((*g - *d).abs()))
                * inv_c;
            let report = totals.map_or(pass.balance, |t| t.then(pass.balance));
            if residual <= self.settings.elastic_tolerance {
                return Ok(converged(pass, report, iteration, residual));
            }
            totals = Some(report);
            // M = 1/(1 + α k p/h), on the film's gap h = H c.
            for (k, m) in weights.iter_mut().enumerate() {
                let local = elastic.compliance.local(&self.grid, self.radius, k);
                let h = state.gap[k] * self.clearance;
                let stiffness = alpha * local * scratch.pressure[k].max(T::zero()) / h;
                *m = T::one() / (T::one() + stiffness.max(T::zero()));
            }
            mixer
                .update(&mut state.deflection[..n], image, residual, weights)
                .map_err(|_| not_converged(iteration, residual))?;
            request.x = self.border_of(pass.solution.displacement);
            request.warm = true;
        }
        Err(not_converged(MAX_ELASTIC_ITERATIONS, residual))
    }

    /// One pass at amplitudes `amplitudes`: the deflection `Ψ a` into the
    /// state, the frozen solve, and `r = Λ Ψᵀ f − a` into `residual`.
    #[allow(clippy::too_many_arguments)]
    fn modal_pass(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        amplitudes: &[T],
        residual: &mut [T],
        scratch: &mut Scratch<'_, T>,
        state: &mut FilmState<'_, T>,
        mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let n = self.grid.len();
        let compliance = &elastic.compliance;
        compliance.modal_field(amplitudes, &mut state.deflection[..n]);
        let pass = self.pass(request, elastic, scratch, state, mem)?;
        compliance.modal_image(&self.grid, self.radius, scratch.pressure, residual);
        for (r, a) in residual.iter_mut().zip(amplitudes) {
            *r -= *a;
        }
        Ok(pass)
    }

    /// The modal Newton iteration (module docs).
    fn solve_modal(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: &mut ModalState<'_, T>,
        scratch: &mut Scratch<'_, T>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let Compliance::Modal { shapes, .. } = elastic.compliance else {
            return Err(KernelError::InvalidInput {
                field: crate::error::InputField::Compliance,
            });
        };
        let n = self.grid.len();
        let m = elastic.compliance.modes();
        let w = ModalNewton::new(m, &mut mem)?;
        let inv_c = T::one() / self.clearance;
        for (weight, shape) in w.weights.iter_mut().zip(shapes.chunks_exact(n)) {
            *weight = shape.iter().fold(T::zero(), |s, v| s.max(v.abs())) * inv_c;
        }
        let merit = |r: &[T], w: &[T]| {
            r.iter()
                .zip(w)
                .fold(T::zero(), |s, (r, w)| s + *r * *r * *w * *w)
        };
        let mut request = *request;
        let mut passes = 0u32;
        scratch.save(state);
        let first = self.modal_pass(
            &request,
            elastic,
            modal.amplitudes,
            w.residual,
            scratch,
            state,
            mem.reborrow(),
        );
        let mut pass = match first {
            Ok(pass) => pass,
            // An extrapolated start the film cannot carry: from the last
            // commit instead.
            Err(_) if modal.amplitudes != modal.committed => {
                scratch.restore(state);
                modal.amplitudes.copy_from_slice(modal.committed);
                passes += 1;
                self.modal_pass(
                    &request,
                    elastic,
                    modal.amplitudes,
                    w.residual,
                    scratch,
                    state,
                    mem.reborrow(),
                )?
            }
            Err(e) => return Err(e),
        };
        passes += 1;
        let mut report = pass.balance;
        let mut fresh = false;
        loop {
            // The gap residual max |Ψ r| / c, on the free pressure buffer.
            elastic.compliance.modal_field(w.residual, scratch.pressure);
            let residual = scratch
                .pressure
                .iter()
                .fold(T::zero(), |s, v| s.max(v.abs()))
                * inv_c;
            if residual <= self.settings.elastic_tolerance {
                return Ok(converged(pass, report, passes, residual));
            }
            if passes >= MAX_ELASTIC_ITERATIONS {
                return Err(not_converged(passes, residual));
            }
            request.x = self.border_of(pass.solution.displacement);
            request.warm = true;
            scratch.save(state);
            if !modal.jacobian_valid {
                // Forward differences, one pass per mode, from the current film.
                for c in 0..m {
                    let h = cst::<T>(MODAL_FD_GAP) / w.weights[c].max(cst(1e-300));
                    w.trial.copy_from_slice(modal.amplitudes);
                    w.trial[c] += h;
                    let column = self.modal_pass(
                        &request,
                        elastic,
                        w.trial,
                        w.trial_residual,
                        scratch,
                        state,
                        mem.reborrow(),
                    )?;
                    passes += 1;
                    report = report.then(column.balance);
                    for row in 0..m {
                        modal.jacobian[row * m + c] = (w.trial_residual[row] - w.residual[row]) / h;
                    }
                    scratch.restore(state);
                }
                modal.jacobian_valid = true;
                fresh = true;
            }
            w.factors.copy_from_slice(modal.jacobian);
            let singular = lu_factor_in_place(w.factors, m, w.pivots).is_err();
            if singular {
                if fresh {
                    return Err(not_converged(passes, residual));
                }
                modal.jacobian_valid = false;
                continue;
            }
            for (s, r) in w.step.iter_mut().zip(w.residual.iter()) {
                *s = -*r;
            }
            lu_solve_in_place(w.factors, m, w.pivots, w.step);
            let base = merit(w.residual, w.weights);
            let mut lambda = T::one();
            let mut accepted = None;
            for _ in 0..=MAX_RETREATS {
                for ((t, a), s) in w
                    .trial
                    .iter_mut()
                    .zip(modal.amplitudes.iter())
                    .zip(w.step.iter())
                {
                    *t = *a + lambda * *s;
                }
                let result = self.modal_pass(
                    &request,
                    elastic,
                    w.trial,
                    w.trial_residual,
                    scratch,
                    state,
                    mem.reborrow(),
                );
                if let Ok(p) = &result {
                    passes += 1;
                    report = report.then(p.balance);
                    if merit(w.trial_residual, w.weights)
                        < base * (T::one() - cst::<T>(1e-4) * lambda)
                    {
                        accepted = Some(*p);
                        break;
                    }
                }
                scratch.restore(state);
                lambda *= cst(0.5);
            }
            let Some(p) = accepted else {
                // The kept Jacobian no longer gives descent: a fresh one
                // from the last accepted film; a fresh one that fails ends it.
                elastic
                    .compliance
                    .modal_field(modal.amplitudes, &mut state.deflection[..n]);
                if fresh {
                    return Err(not_converged(passes, residual));
                }
                modal.jacobian_valid = false;
                continue;
            };
            // Broyden: J += (y − J s) sᵀ / (sᵀ s), s = λ δa, y = Δr.
            let ss = w.step.iter().fold(T::zero(), |s, v| s + *v * *v) * lambda * lambda;
            for row in 0..m {
                let js = (0..m).fold(T::zero(), |s, c| {
                    s + modal.jacobian[row * m + c] * lambda * w.step[c]
                });
                let y = w.trial_residual[row] - w.residual[row];
                let factor = (y - js) / ss;
                for c in 0..m {
                    modal.jacobian[row * m + c] += factor * lambda * w.step[c];
                }
            }
            modal.amplitudes.copy_from_slice(w.trial);
            w.residual.copy_from_slice(w.trial_residual);
            pass = p;
            // A kept Jacobian that needed heavy damping is out of date.
            if !fresh && lambda < cst(STALE_STEP) {
                modal.jacobian_valid = false;
            }
            fresh = false;
        }
    }
}

/// The converged report: `pass`'s solution, film report and load
/// residual with the counts of `report` (all passes).
fn converged<T: Real>(
    pass: Equilibrium<T>,
    report: CoupledReport<T>,
    iterations: u32,
    residual: T,
) -> Equilibrium<T> {
    Equilibrium {
        solution: pass.solution,
        balance: CoupledReport {
            film: pass.balance.film,
            load_residual: pass.balance.load_residual,
            elastic_iterations: iterations,
            elastic_residual: residual,
            ..report
        },
    }
}

fn not_converged<T: Real>(iterations: u32, residual: T) -> KernelError {
    KernelError::NotConverged {
        solver: Solver::Elastic,
        iterations,
        residual: to_f64(residual),
    }
}
