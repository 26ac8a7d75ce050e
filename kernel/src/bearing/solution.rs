//! Integrals and extremes of a solved film (SI, `PHYSICS.md` §1–3).
//!
//! With node areas `A_k R²` (trapezoidal rule, [`crate::grid`]):
//!
//! ```text
//! W       = Σ_k p_k n(θ_k) A_k R²                      force of the film on the bore
//! W_asp   = Σ_k p_asp(h_k) n(θ_k) A_k R²                 asperity share of the load
//! F_f     = Σ_k [θ_f,k μ U / h_k + (h_k/2) ∂p/∂x|_k] A_k R²   fluid drag on the journal
//!         + sgn(U) μ_b Σ_k p_asp,k A_k R²                      asperity drag
//! S       = (R/c)² μ N / (W/(L D)),  N = ω/(2π)        Sommerfeld number
//! ```
//!
//! With average flow the fluid shear is `τ = μU/h (φ_f − φ_fs) + φ_fp (h/2) ∂p/∂x`
//! (Patir–Cheng shear-stress factors at `h/σ`, [`crate::flow_factors`]).
//! The load `W` is the sum of the film and asperity shares. With
//! [`CavitatedShear::FullFilm`] the Couette shear is not scaled by `θ_f`.
//! `n(θ) = (cos θ, sin θ)`. The friction force is positive when it resists a
//! positive journal speed; `∂p/∂x` is the central difference in θ. The
//! attitude angle is the angle from the load direction to the journal
//! displacement, measured in the sense of rotation (positive in normal
//! operation: the journal runs ahead of the load). The cavitated fraction is
//! the area share of nodes with `r > 10⁻⁶`.
//!

use super::{Bearing, CavitatedShear, OperatingPoint};
use crate::film::{FilmProblem, FilmReport, boundary_flows, liquid_volume};
use crate::flow_factors::phi_f;
use crate::grid::wrap_angle;
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst};

/// Void fraction above which a node counts as cavitated in [`SteadySolution::cavitated_fraction`].
pub const CAVITATED_THRESHOLD: f64 = 1e-6;

/// Integrals and extremes of a solved film, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadySolution<T> {
    /// Journal displacement `(e_x, e_y)`, m.
    pub displacement: [T; 2],
    /// Eccentricity ratio `|e|/c_op`.
    pub eccentricity_ratio: T,
    /// Force of the film on the bore, N (rod frame).
    pub load: [T; 2],
    /// Its magnitude, N.
    pub load_magnitude: T,
    /// Share of the load carried by the film pressure, N.
    pub film_load: [T; 2],
    /// Share of the load carried by asperity contact, N.
    pub asperity_load: [T; 2],
    /// Attitude angle, rad (see the module docs).
    pub attitude_angle: T,
    /// Sommerfeld number `(R/c)² μ N / P` (0 without rotation).
    pub sommerfeld: T,
    /// Largest film pressure, Pa.
    pub max_pressure: T,
    /// Where: shell angle (rad) and axial position (m).
    pub max_pressure_at: [T; 2],
    /// Largest asperity contact pressure, Pa.
    pub max_asperity_pressure: T,
    /// Where: shell angle (rad) and axial position (m).
    pub max_asperity_pressure_at: [T; 2],
    /// Real contact area over nominal area, averaged over the bearing surface.
    pub contact_area_fraction: T,
    /// Smallest film thickness, m.
    pub min_film: T,
    /// Where: shell angle (rad) and axial position (m).
    pub min_film_at: [T; 2],
    /// Friction force on the journal, N (positive resists positive rotation):
    /// fluid plus asperity shear.
    pub friction_force: T,
    /// Fluid shear part of the friction force, N.
    pub fluid_friction_force: T,
    /// Asperity shear part `μ_b ∫ p_asp dA` of the friction force, N.
    pub asperity_friction_force: T,
    /// Friction power `F_f U`, W.
    pub friction_power: T,
    /// Side leakage through both axial edges, m³/s.
    pub side_flow: T,
    /// Net flow from the supply regions into the film, m³/s.
    pub supply_flow: T,
    /// Gross flow from the supply regions into the film (inlet flow), m³/s.
    pub inlet_flow: T,
    /// Cavitated area fraction.
    pub cavitated_fraction: T,
    /// Liquid volume `Σ θ_f h A` of the film domain (free nodes), m³.
    pub liquid_volume: T,
    /// Operating radial clearance, m.
    pub clearance: T,
    /// The film solver's report.
    pub film: FilmReport<T>,
}

impl<T: Real> SteadySolution<T> {
    /// The name of the first output that is not a finite number, if any.
    pub fn non_finite(&self) -> Option<&'static str> {
        let outputs: [(&'static str, &[T]); 19] = [
            ("displacement", &self.displacement),
            ("eccentricity ratio", &[self.eccentricity_ratio]),
            ("load", &[self.load[0], self.load[1], self.load_magnitude]),
            ("film load", &self.film_load),
            ("asperity load", &self.asperity_load),
            ("attitude angle", &[self.attitude_angle]),
            ("Sommerfeld number", &[self.sommerfeld]),
            ("maximum pressure", &[self.max_pressure]),
            ("maximum asperity pressure", &[self.max_asperity_pressure]),
            ("contact area", &[self.contact_area_fraction]),
            ("minimum film", &[self.min_film]),
            (
                "friction force",
                &[
                    self.friction_force,
                    self.fluid_friction_force,
                    self.asperity_friction_force,
                ],
            ),
            ("friction power", &[self.friction_power]),
            ("side flow", &[self.side_flow]),
            ("supply flow", &[self.supply_flow, self.inlet_flow]),
            ("cavitated area", &[self.cavitated_fraction]),
            ("liquid volume", &[self.liquid_volume]),
            ("clearance", &[self.clearance]),
            (
                "film residual",
                &[self.film.mass_residual, self.film.complementarity_residual],
            ),
        ];
        let places = [
            self.max_pressure_at,
            self.max_asperity_pressure_at,
            self.min_film_at,
        ];
        if places.iter().flatten().any(|x| !x.is_finite()) {
            return Some("position of an extreme");
        }
        outputs
            .iter()
            .find(|(_, x)| x.iter().any(|x| !x.is_finite()))
            .map(|(name, _)| *name)
    }
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn integrate(
        &self,
        op: &OperatingPoint<T>,
        displacement: [T; 2],
        problem: &FilmProblem<'_, T>,
        p: &[T],
        r: &[T],
        asperity_pressure: &[T],
        report: FilmReport<T>,
    ) -> SteadySolution<T> {
        let g = &self.grid;
        let (rr, c, mu) = (self.radius, self.clearance, self.spec.viscosity);
        let p_ref = self.pressure_scale(op);
        let omega = problem.speed;
        let half: T = cst(0.5);
        let full_film_shear = self.friction.cavitated_shear == CavitatedShear::FullFilm;
        // Dimensionless film sums, then SI asperity sums.
        let mut film_force = [T::zero(); 2];
        let mut drag = T::zero();
        let mut cav_area = T::zero();
        let mut asp_force = [T::zero(); 2];
        let mut asp_normal = T::zero();
        let mut contact_area = T::zero();
        let lowest = T::min_value().unwrap_or(-T::one() / T::default_epsilon());
        let mut p_max = (lowest, 0usize);
        let mut asp_max = (lowest, 0usize);
        let mut h_min = (
            T::max_value().unwrap_or(T::one() / T::default_epsilon()),
            0usize,
        );
        let two_dth = g.d_theta() + g.d_theta();
        for i in 0..g.n_theta() {
            let (s, cs) = g.theta(i).sin_cos();
            for j in 0..g.n_z() {
                let k = g.index(i, j);
                let a = g.area(j);
                let (pk, hk) = (p[k], problem.gap[k]);
                film_force[0] += pk * cs * a;
                film_force[1] += pk * s * a;
                let dpdth = (p[g.index(g.next(i), j)] - p[g.index(g.prev(i), j)]) / two_dth;
                let couette_share = if full_film_shear {
                    T::one()
                } else {
                    T::one() - r[k]
                };
                let (shear_factor, poiseuille_factor) = match problem.average_flow {
                    None => (T::one(), T::one()),
                    Some(avg) => {
                        let hs = hk / avg.sigma;
                        (phi_f(hs) - avg.factors.phi_fs(hs), avg.factors.phi_fp(hs))
                    }
                };
                drag += (couette_share * shear_factor * omega / hk
                    + poiseuille_factor * hk * half * dpdth)
                    * a;
                let pa = asperity_pressure[k];
                asp_force[0] += pa * cs * a;
                asp_force[1] += pa * s * a;
                asp_normal += pa * a;
                contact_area += self.asperity.contact_area_ratio(hk * c, pa) * a;
                if r[k] > cst(CAVITATED_THRESHOLD) {
                    cav_area += a;
                }
                if pk > p_max.0 {
                    p_max = (pk, k);
                }
                if pa > asp_max.0 {
                    asp_max = (pa, k);
                }
                if hk < h_min.0 {
                    h_min = (hk, k);
                }
            }
        }
        let area_scale = rr * rr;
        let film_load = [
            film_force[0] * p_ref * area_scale,
            film_force[1] * p_ref * area_scale,
        ];
        let asperity_load = [asp_force[0] * area_scale, asp_force[1] * area_scale];
        let load = [
            film_load[0] + asperity_load[0],
            film_load[1] + asperity_load[1],
        ];
        let load_magnitude = (load[0] * load[0] + load[1] * load[1]).sqrt();
        let at = |k: usize| [g.theta(k / g.n_z()), g.zeta(k % g.n_z()) * rr];
        let speed_sign = if op.journal_speed < T::zero() {
            -T::one()
        } else {
            T::one()
        };
        let attitude = if load_magnitude > T::zero() {
            speed_sign * wrap_angle(displacement[1].atan2(displacement[0]) - load[1].atan2(load[0]))
        } else {
            T::zero()
        };
        let rev_per_s = op.journal_speed.abs() / T::two_pi();
        let sommerfeld = if load_magnitude > T::zero() {
            let unit_load = load_magnitude / (self.spec.length * self.spec.diameter);
            (rr / c) * (rr / c) * mu * rev_per_s / unit_load
        } else {
            T::zero()
        };
        let flows = boundary_flows(problem, p, r);
        let flow_scale = c * op.reference_speed * rr * rr / cst::<T>(12.0);
        let fluid_friction = drag * mu * op.reference_speed * rr / c * area_scale;
        let asperity_friction = if op.journal_speed == T::zero() {
            T::zero()
        } else {
            speed_sign * self.friction.boundary_coefficient * asp_normal * area_scale
        };
        let friction_force = fluid_friction + asperity_friction;
        SteadySolution {
            displacement,
            eccentricity_ratio: (displacement[0] * displacement[0]
                + displacement[1] * displacement[1])
                .sqrt()
                / c,
            load,
            load_magnitude,
            film_load,
            asperity_load,
            attitude_angle: attitude,
            sommerfeld,
            max_pressure: p_max.0 * p_ref,
            max_pressure_at: at(p_max.1),
            max_asperity_pressure: asp_max.0,
            max_asperity_pressure_at: at(asp_max.1),
            contact_area_fraction: contact_area / g.total_area(),
            min_film: h_min.0 * c,
            min_film_at: at(h_min.1),
            friction_force,
            fluid_friction_force: fluid_friction,
            asperity_friction_force: asperity_friction,
            friction_power: friction_force * op.journal_speed * rr,
            side_flow: flows.side_out * flow_scale,
            supply_flow: flows.supply_net * flow_scale,
            inlet_flow: flows.supply_out * flow_scale,
            cavitated_fraction: cav_area / g.total_area(),
            liquid_volume: liquid_volume(problem, r) * c * area_scale,
            clearance: c,
            film: report,
        }
    }
}
