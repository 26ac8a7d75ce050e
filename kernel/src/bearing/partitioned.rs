//! The partitioned iteration of film and elastic deflection
//! ([`crate::elastic`]): film, contact and load balance at a frozen
//! deflection, then the deflection of their pressures, accelerated by
//! Anderson's method, until the two agree to the film tolerance.

use super::{Bearing, Equilibrium, FilmRequest, FilmState};
use crate::coupled::CoupledReport;
use crate::elastic::{Anderson, Elastic, MAX_ELASTIC_ITERATIONS};
use crate::error::{KernelError, Solver};
use crate::memory::Memory;
use crate::models::{AsperityModel, CavitationModel, DamageLaw};
use crate::scalar::{Real, to_f64};

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>, D: DamageLaw<T>> Bearing<T, C, A, D> {
    /// Solves `request` with the compliance of `elastic`, starting from
    /// the deflection in `state` (module docs). Each pass is a whole
    /// frozen-gap solve warm-started from the last; the report adds their
    /// counts.
    pub(super) fn solve_partitioned(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let n = self.grid.len();
        let field = mem.take_reals(n)?;
        let pressure = mem.take_reals(n)?;
        let image = mem.take_reals(n)?;
        let mut mixer = Anderson::new(n, &mut mem)?;
        let mut request = *request;
        let p_ref = self.pressure_scale(request.op);
        let inv_c = T::one() / self.clearance;
        let mut totals: Option<CoupledReport<T>> = None;
        let mut residual = T::zero();
        for iteration in 0..MAX_ELASTIC_ITERATIONS {
            field.copy_from_slice(&state.deflection[..n]);
            if let Some(offset) = elastic.offset {
                for (f, o) in field.iter_mut().zip(offset) {
                    *f += *o;
                }
            }
            let pass = self.solve_frozen(&request, Some(field), state, mem.reborrow())?;
            for ((p, film), contact) in pressure
                .iter_mut()
                .zip(state.pressure.iter())
                .zip(state.asperity_pressure.iter())
            {
                *p = *film * p_ref + *contact;
            }
            elastic
                .compliance
                .deflect(&self.grid, self.radius, pressure, image, mem.reborrow())?;
            residual = image
                .iter()
                .zip(state.deflection.iter())
                .fold(T::zero(), |m, (g, d)| m.max((*g - *d).abs()))
                * inv_c;
            let report = totals.map_or(pass.balance, |t| t.then(pass.balance));
            if residual <= self.settings.tolerance {
                return Ok(Equilibrium {
                    solution: pass.solution,
                    balance: CoupledReport {
                        elastic_iterations: iteration + 1,
                        elastic_residual: residual,
                        ..report
                    },
                });
            }
            totals = Some(report);
            mixer
                .update(&mut state.deflection[..n], image, residual)
                .map_err(|_| KernelError::NotConverged {
                    solver: Solver::Elastic,
                    iterations: iteration + 1,
                    residual: to_f64(residual),
                })?;
            request.x = self.border_of(pass.solution.displacement);
            request.warm = true;
        }
        Err(KernelError::NotConverged {
            solver: Solver::Elastic,
            iterations: MAX_ELASTIC_ITERATIONS,
            residual: to_f64(residual),
        })
    }
}
