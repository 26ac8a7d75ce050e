//! Film thickness assembly (`PHYSICS.md` §1).
//!
//! ```text
//! h(θ, z) = c_op − e_x cos θ − e_y sin θ + h_prof(θ, z) + δ_el(θ, z)
//! ```
//!
//! * `c_op = c_cold + ΔT (α_rod − α_pin) R`: radial clearance at operating
//!   temperature ([`Clearance::operating`]).
//! * `e = (e_x, e_y)`: journal centre displacement in the rod frame; the film is
//!   thinnest in the direction of `e`.
//! * `h_prof = Δh_lemon + Δh_crush` ([`BoreProfile`]). With `ψ` the angular
//!   distance from the nearest split line (90° or 270°), a lemon shell thinned
//!   by `h_l` at `ψ = α_l` adds `h_l (1 − sin ψ)/(1 − sin α_l)`; a crush relief
//!   of depth `Cr_d` and arc length `Cr_w` adds `Cr_d (1 − Rψ/Cr_w)` for
//!   `Rψ < Cr_w` on both sides of each split line.
//! * `δ_el`: an additive elastic displacement field (positive opens the gap),
//!   supplied by the caller; zero when absent.
//!
//! The kernel stores the dimensionless gap `H = h / c_op`.

use crate::error::{InputField, KernelError, check_len};
use crate::grid::{Grid, wrap_angle};
use crate::scalar::Real;

/// Cold clearance and the data for its thermal change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance<T> {
    /// Radial clearance at assembly temperature, m.
    pub cold: T,
    /// Uniform temperature rise from assembly to operation `ΔT`, K.
    pub temperature_rise: T,
    /// Linear expansion coefficient of the rod bore, 1/K.
    pub alpha_rod: T,
    /// Linear expansion coefficient of the pin (journal), 1/K.
    pub alpha_pin: T,
}

impl<T: Real> Clearance<T> {
    /// A clearance without thermal change.
    pub fn fixed(cold: T) -> Self {
        Self {
            cold,
            temperature_rise: T::zero(),
            alpha_rod: T::zero(),
            alpha_pin: T::zero(),
        }
    }

    /// Operating radial clearance `c_op = c_cold + ΔT (α_rod − α_pin) R`, m.
    ///
    /// # Errors
    /// [`InputField::RadialClearance`] if `c_cold` is not positive and finite;
    /// [`InputField::ThermalClearance`] if the thermal inputs are not finite or
    /// close the clearance (`c_op ≤ 0`).
    pub fn operating(&self, radius: T) -> Result<T, KernelError> {
        if !(self.cold > T::zero() && self.cold.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::RadialClearance,
            });
        }
        let c = self.cold + self.temperature_rise * (self.alpha_rod - self.alpha_pin) * radius;
        if !(c > T::zero() && c.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::ThermalClearance,
            });
        }
        Ok(c)
    }
}

/// Lemon (eccentric-wall) shell: wall thinned by `depth` at angle `angle` from the split line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemon<T> {
    /// Extra gap `h_l` at `ψ = α_l`, m.
    pub depth: T,
    /// Reference angle `α_l` from the split line, rad, in `[0, π/2)`.
    pub angle: T,
}

/// Crush relief at both split lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrushRelief<T> {
    /// Extra gap `Cr_d` at the joint face, m.
    pub depth: T,
    /// Arc length `Cr_w` from the joint face over which the relief tapers to zero, m.
    pub width: T,
}

/// Bore profile `h_prof(θ)`: optional lemon shape and crush relief.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoreProfile<T> {
    /// Lemon shell, if any.
    pub lemon: Option<Lemon<T>>,
    /// Crush relief, if any.
    pub crush: Option<CrushRelief<T>>,
}

impl<T: Real> BoreProfile<T> {
    /// Checks the profile parameters.
    ///
    /// # Errors
    /// [`InputField::LemonProfile`] or [`InputField::CrushRelief`] for negative
    /// or non-finite values, `α_l` outside `[0, π/2)`, or a zero relief width.
    pub fn validate(&self) -> Result<(), KernelError> {
        if let Some(l) = self.lemon {
            let ok = l.depth >= T::zero()
                && l.depth.is_finite()
                && l.angle >= T::zero()
                && l.angle < T::frac_pi_2();
            if !ok {
                return Err(KernelError::InvalidInput {
                    field: InputField::LemonProfile,
                });
            }
        }
        if let Some(c) = self.crush {
            let ok = c.depth >= T::zero()
                && c.depth.is_finite()
                && c.width > T::zero()
                && c.width.is_finite();
            if !ok {
                return Err(KernelError::InvalidInput {
                    field: InputField::CrushRelief,
                });
            }
        }
        Ok(())
    }

    /// Whether the profile adds no gap anywhere (a cylindrical bore): no
    /// lemon shape and no crush relief, or both of zero depth.
    pub fn is_plain(&self) -> bool {
        self.lemon.is_none_or(|l| l.depth == T::zero())
            && self.crush.is_none_or(|c| c.depth == T::zero())
    }

    /// Extra gap `h_prof(θ)` in m at shell angle `theta` on a bore of `radius`.
    pub fn extra_gap(&self, theta: T, radius: T) -> T {
        let psi = split_distance(theta);
        let mut dh = T::zero();
        if let Some(l) = self.lemon {
            dh += l.depth * (T::one() - psi.sin()) / (T::one() - l.angle.sin());
        }
        if let Some(c) = self.crush {
            let s = radius * psi;
            if s < c.width {
                dh += c.depth * (T::one() - s / c.width);
            }
        }
        dh
    }
}

/// Angular distance `ψ ∈ [0, π/2]` from `theta` to the nearest split line (90° or 270°).
pub fn split_distance<T: Real>(theta: T) -> T {
    let h = T::frac_pi_2();
    let d1 = wrap_angle(theta - h).abs();
    let d2 = wrap_angle(theta - h - T::pi()).abs();
    d1.min(d2)
}

/// Everything that shapes the gap except the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapInputs<'a, T> {
    /// Bearing radius `R`, m.
    pub radius: T,
    /// Operating radial clearance `c_op`, m (the gap scale).
    pub clearance: T,
    /// Journal displacement `(e_x, e_y)` in the rod frame, m.
    pub displacement: [T; 2],
    /// Bore profile.
    pub profile: &'a BoreProfile<T>,
    /// Elastic radial displacement per node, m (positive opens the gap); `None` for rigid surfaces.
    pub elastic: Option<&'a [T]>,
    /// Whether the gap may close (`H ≤ 0`): a deforming contact keeps the
    /// film open ([`crate::models::AsperityModel::film_gap_floor`]), so only
    /// non-finite values are errors.
    pub may_close: bool,
}

impl<T: Real> GapInputs<'_, T> {
    /// The rigid gap `1 + (h_prof(θ) − e_x cos θ − e_y sin θ)/c_op` of the
    /// grid column at angle `theta` with `(sin θ, cos θ)` = `trig`, before
    /// the elastic field: the same along z.
    #[inline]
    pub fn column_gap(&self, theta: T, trig: (T, T)) -> T {
        self.rigid_gap(self.profile.extra_gap(theta, self.radius), trig)
    }

    /// [`GapInputs::column_gap`] of a column whose profile gap
    /// `h_prof(θ)` (m, [`BoreProfile::extra_gap`]) is `extra`.
    #[inline]
    pub fn rigid_gap(&self, extra: T, (s, c): (T, T)) -> T {
        let [ex, ey] = self.displacement;
        let inv_c = T::one() / self.clearance;
        T::one() + (extra - ex * c - ey * s) * inv_c
    }
}

/// Fills `out` with the dimensionless gap `H = h/c_op` at every node.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] if `out` (or the elastic field) is shorter
/// than the grid; [`KernelError::FilmCollapse`] naming the first node where
/// `H ≤ 0` (unless `inputs.may_close`) or is not finite.
pub fn fill_gap<T: Real>(
    grid: &Grid<T>,
    inputs: &GapInputs<'_, T>,
    out: &mut [T],
) -> Result<(), KernelError> {
    fill_gap_columns(
        grid,
        inputs,
        |i| {
            let th = grid.theta(i);
            inputs.column_gap(th, th.sin_cos())
        },
        out,
    )
}

/// [`fill_gap`] with the rigid gap of grid column `i` from `rigid(i)`
/// ([`GapInputs::column_gap`]), for a caller that keeps the columns'
/// trigonometry and profile.
///
/// # Errors
/// Those of [`fill_gap`].
pub fn fill_gap_columns<T: Real>(
    grid: &Grid<T>,
    inputs: &GapInputs<'_, T>,
    rigid: impl Fn(usize) -> T,
    out: &mut [T],
) -> Result<(), KernelError> {
    let n = grid.len();
    check_len("gap", out, n)?;
    if let Some(el) = inputs.elastic {
        check_len("elastic displacement", el, n)?;
    }
    let inv_c = T::one() / inputs.clearance;
    for i in 0..grid.n_theta() {
        let rigid = rigid(i);
        for j in 0..grid.n_z() {
            let k = grid.index(i, j);
            let el = inputs.elastic.map_or(T::zero(), |e| e[k] * inv_c);
            let h = rigid + el;
            if !(h.is_finite() && (inputs.may_close || h > T::zero())) {
                return Err(KernelError::FilmCollapse { node: k });
            }
            out[k] = h;
        }
    }
    Ok(())
}

/// Fills `out` with `∂H/∂τ = −(ė_x cos θ + ė_y sin θ)/(c_op ω_ref)` for a journal
/// moving at velocity `velocity` (m/s) with reference speed `omega_ref` (rad/s).
///
/// # Errors
/// [`KernelError::BufferTooSmall`] if `out` is shorter than the grid.
pub fn fill_gap_rate<T: Real>(
    grid: &Grid<T>,
    clearance: T,
    omega_ref: T,
    velocity: [T; 2],
    out: &mut [T],
) -> Result<(), KernelError> {
    check_len("gap rate", out, grid.len())?;
    let scale = T::one() / (clearance * omega_ref);
    for i in 0..grid.n_theta() {
        let (s, c) = grid.theta(i).sin_cos();
        let rate = -(velocity[0] * c + velocity[1] * s) * scale;
        for j in 0..grid.n_z() {
            out[grid.index(i, j)] = rate;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::AxialBoundary;

    const DEG: f64 = core::f64::consts::PI / 180.0;

    #[test]
    fn thermal_clearance_titanium_on_steel_shrinks() {
        // c_op = 50 µm + 120 K (8.6e-6 − 11.5e-6)/K × 0.025 m = 50 µm − 8.7 µm.
        let c = Clearance {
            cold: 50e-6,
            temperature_rise: 120.0,
            alpha_rod: 8.6e-6,
            alpha_pin: 11.5e-6,
        };
        let op: f64 = c.operating(0.025).unwrap();
        assert!((op - 41.3e-6).abs() < 1e-12, "{op}");
        assert!(Clearance::fixed(0.0f64).operating(0.02).is_err());
        assert!(Clearance::fixed(-1e-6f64).operating(0.02).is_err());
        let closing = Clearance {
            temperature_rise: 1e4,
            ..c
        };
        assert_eq!(
            closing.operating(0.025),
            Err(KernelError::InvalidInput {
                field: InputField::ThermalClearance
            })
        );
    }

    #[test]
    fn lemon_and_crush_hand_values() {
        let r = 0.025;
        let p = BoreProfile {
            lemon: Some(Lemon {
                depth: 10e-6,
                angle: 30.0 * DEG,
            }),
            crush: Some(CrushRelief {
                depth: 8e-6,
                width: 0.004,
            }),
        };
        // Crown (θ = 0, ψ = 90°): nothing.
        assert!(p.extra_gap(0.0, r).abs() < 1e-18);
        // ψ = 30°: lemon = h_l exactly; crush off (Rψ = 13 mm > 4 mm).
        assert!((p.extra_gap(60.0 * DEG, r) - 10e-6).abs() < 1e-15);
        // At the split (ψ = 0): lemon h_l/(1 − ½) = 20 µm, crush full 8 µm.
        assert!((p.extra_gap(90.0 * DEG, r) - 28e-6).abs() < 1e-15);
        assert!((p.extra_gap(270.0 * DEG, r) - 28e-6).abs() < 1e-15);
        // Rψ = 2 mm (half the relief width) on the cap side of 270°.
        let psi = 0.002 / r;
        let th = 270.0 * DEG - psi;
        let lemon = 10e-6 * (1.0 - psi.sin()) / 0.5;
        assert!((p.extra_gap(th, r) - (lemon + 4e-6)).abs() < 1e-15);
        assert!(p.validate().is_ok());
        let bad = BoreProfile {
            lemon: Some(Lemon {
                depth: 1e-6,
                angle: 90.0 * DEG,
            }),
            crush: None,
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn gap_hand_values_and_collapse() {
        let g = Grid::<f64>::new(8, 3, 1.0, AxialBoundary::Ambient).unwrap();
        let profile = BoreProfile::default();
        let el = [1e-6; 24];
        let inputs = GapInputs {
            radius: 0.025,
            clearance: 50e-6,
            displacement: [20e-6, 10e-6],
            profile: &profile,
            elastic: Some(&el),
            may_close: false,
        };
        let mut h = [0.0; 24];
        fill_gap(&g, &inputs, &mut h).unwrap();
        // θ = 0: (50 − 20 + 1)/50; θ = 90°: (50 − 10 + 1)/50; θ = 180°: (50 + 20 + 1)/50.
        assert!((h[g.index(0, 1)] - 31.0 / 50.0).abs() < 1e-12);
        assert!((h[g.index(2, 2)] - 41.0 / 50.0).abs() < 1e-12);
        assert!((h[g.index(4, 0)] - 71.0 / 50.0).abs() < 1e-12);
        let touching = GapInputs {
            displacement: [60e-6, 0.0],
            elastic: None,
            ..inputs
        };
        assert_eq!(
            fill_gap(&g, &touching, &mut h),
            Err(KernelError::FilmCollapse { node: 0 })
        );
        // A deforming contact lets the rigid gap close: (50 − 60)/50 at θ = 0.
        let pressed = GapInputs {
            may_close: true,
            ..touching
        };
        fill_gap(&g, &pressed, &mut h).unwrap();
        assert!((h[g.index(0, 1)] + 0.2).abs() < 1e-12);
        assert!(matches!(
            fill_gap(&g, &inputs, &mut h[..5]),
            Err(KernelError::BufferTooSmall { .. })
        ));
    }
}
