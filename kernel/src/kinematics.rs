//! Crank-slider kinematics and the two-mass bearing load of a big end
//! (`PHYSICS.md` §4).
//!
//! ## Frames
//!
//! Engine frame: the cylinder axis points up (`+y`), the crank centre is the
//! origin, the crank angle `φ` is measured from TDC and the crank turns at
//! constant `ω`, so the crankpin sits at `R_c (sin φ, cos φ)`. Four-stroke
//! cycle: `φ ∈ [0, 4π)`, firing TDC at `φ = 2π` (360°).
//!
//! ## Kinematics
//!
//! ```text
//! λ = R_c / L_r,   sin β = λ sin φ,   Q = √(1 − λ² sin² φ) = cos β
//! y_p = R_c cos φ + L_r Q                                   (piston pin height)
//! a_p = ω² R_c [−cos φ − λ (cos² φ − sin² φ)/Q − λ³ sin² φ cos² φ / Q³]
//! β̇   = ω λ cos φ / Q
//! ω_rel = ω + β̇                   (crankpin relative to the bore)
//! ```
//!
//! `a_p = d²y_p/dt²` follows from `dQ/dφ = −λ² sin φ cos φ / Q`. The
//! relative speed is `ω(1 + λ)` at TDC and `ω(1 − λ)` at BDC.
//!
//! Rod frame (bore frame, `PHYSICS.md` §1): `x̂_rod = (−sin β, cos β)` points
//! from the big end to the small end (`θ = 0`), `ŷ_rod = (cos β, sin β)`
//! (`θ = 90°`). A crankpin oil hole at crank-fixed angle `θ_h0` sits in the
//! bore frame at `θ_h(φ) = θ_h0 + φ + β(φ)`: it advances at `ω_rel`.
//!
//! ## Two-mass bearing load
//!
//! The reciprocating mass `m_rec` moves with the piston, the rotating mass
//! `m_rot` with the crankpin, whose acceleration is
//! `a_pin = −R_c ω² (sin φ, cos φ)`. With the gas force
//! `F_g = p_cyl π B²/4` the rod carries the compressive force
//!
//! ```text
//! s = (F_g + m_rec a_p) / cos β
//! ```
//!
//! and the bearing load, the force of the film on the bore in the rod frame,
//! is `W = s x̂_rod + m_rot a_pin`:
//!
//! ```text
//! W_x = s + m_rot a_pin·x̂_rod = s − m_rot R_c ω² cos(φ + β)
//! W_y =     m_rot a_pin·ŷ_rod =   − m_rot R_c ω² sin(φ + β)
//! ```
//!
//! Sign checks: at firing TDC with gas only `W = (+F_g, 0)` (the film pushes
//! the rod towards the small end); at gas-exchange TDC without gas
//! `W_x = −(m_rec (1 + λ) + m_rot) R_c ω²` (the cap shell is loaded).

use crate::error::{InputField, KernelError};
use crate::scalar::{Real, cst};

/// A crank-slider mechanism with a two-mass rod model, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankSlider<T> {
    /// Crank radius `R_c` (half the stroke), m.
    pub crank_radius: T,
    /// Rod length `L_r`, big-end to small-end centre, m.
    pub rod_length: T,
    /// Piston (bore) diameter `B`, m.
    pub piston_diameter: T,
    /// Reciprocating mass `m_rec` (piston, rings, pin, small-end share of the rod), kg.
    pub reciprocating_mass: T,
    /// Rotating mass `m_rot` (big-end share of the rod, cap, shells), kg.
    pub rotating_mass: T,
    /// Crank angular speed `ω`, rad/s.
    pub crank_speed: T,
}

/// `Ok(())` if `ok`, else an invalid-input error for `field`.
fn check(ok: bool, field: InputField) -> Result<(), KernelError> {
    if ok {
        Ok(())
    } else {
        Err(KernelError::InvalidInput { field })
    }
}

impl<T: Real> CrankSlider<T> {
    /// Checks the inputs.
    ///
    /// # Errors
    /// [`KernelError::InvalidInput`] with [`InputField::CrankRadius`],
    /// [`InputField::RodLength`] or [`InputField::PistonDiameter`] if a length
    /// is not positive and finite, [`InputField::RodLength`] if `λ = R_c/L_r ≥
    /// 1` (the rod cannot follow the crank), [`InputField::ReciprocatingMass`]
    /// or [`InputField::RotatingMass`] if a mass is negative or not finite,
    /// [`InputField::CrankSpeed`] if the speed is not finite.
    pub fn validate(&self) -> Result<(), KernelError> {
        let positive = |x: T| x > T::zero() && x.is_finite();
        let mass = |x: T| x >= T::zero() && x.is_finite();
        check(positive(self.crank_radius), InputField::CrankRadius)?;
        check(positive(self.rod_length), InputField::RodLength)?;
        check(self.rod_ratio() < T::one(), InputField::RodLength)?;
        check(positive(self.piston_diameter), InputField::PistonDiameter)?;
        check(mass(self.reciprocating_mass), InputField::ReciprocatingMass)?;
        check(mass(self.rotating_mass), InputField::RotatingMass)?;
        check(self.crank_speed.is_finite(), InputField::CrankSpeed)
    }

    /// Rod ratio `λ = R_c / L_r`.
    pub fn rod_ratio(&self) -> T {
        self.crank_radius / self.rod_length
    }

    /// `(sin φ, cos φ, λ, Q = cos β)`.
    fn parts(&self, phi: T) -> (T, T, T, T) {
        let (s, c) = phi.sin_cos();
        let lambda = self.rod_ratio();
        let ls = lambda * s;
        (s, c, lambda, (T::one() - ls * ls).sqrt())
    }

    /// Rod angle `β = asin(λ sin φ)`, rad (positive when the big end is on
    /// the `+x` side of the cylinder axis, i.e. for `0 < φ < π`).
    pub fn rod_angle(&self, phi: T) -> T {
        (self.rod_ratio() * phi.sin()).asin()
    }

    /// Rod angular rate `β̇ = ω λ cos φ / Q`, rad/s.
    pub fn rod_rate(&self, phi: T) -> T {
        let (_, c, lambda, q) = self.parts(phi);
        self.crank_speed * lambda * c / q
    }

    /// Piston pin height above the crank centre `y_p = R_c cos φ + L_r Q`, m.
    pub fn piston_position(&self, phi: T) -> T {
        let (_, c, _, q) = self.parts(phi);
        self.crank_radius * c + self.rod_length * q
    }

    /// Piston acceleration `a_p = d²y_p/dt²` (positive up), m/s².
    pub fn piston_acceleration(&self, phi: T) -> T {
        let (s, c, lambda, q) = self.parts(phi);
        let (s2, c2) = (s * s, c * c);
        let w = self.crank_speed;
        w * w
            * self.crank_radius
            * (-c - lambda * (c2 - s2) / q - lambda * lambda * lambda * s2 * c2 / (q * q * q))
    }

    /// Angular speed of the crankpin relative to the bore
    /// `ω_rel = ω + β̇`, rad/s; the sliding speed is `U = R ω_rel`.
    pub fn relative_speed(&self, phi: T) -> T {
        self.crank_speed + self.rod_rate(phi)
    }

    /// Bore-frame angle `θ_h = θ_h0 + φ + β(φ)` of a crankpin oil hole at
    /// crank-fixed angle `theta_h0`, wrapped to `[0, 2π)`, rad.
    pub fn oil_hole_angle(&self, theta_h0: T, phi: T) -> T {
        let two_pi = T::two_pi();
        let a = theta_h0 + phi + self.rod_angle(phi);
        let wrapped = a - two_pi * (a / two_pi).floor();
        // Rounding can land a value just below a multiple of 2π on 2π itself.
        if wrapped >= two_pi {
            wrapped - two_pi
        } else {
            wrapped
        }
    }

    /// Bearing load `W = (W_x, W_y)` in the rod frame (force of the film on
    /// the bore), N, at crank angle `phi` with cylinder pressure
    /// `cylinder_pressure` (Pa, relative to the crankcase).
    pub fn bearing_load(&self, phi: T, cylinder_pressure: T) -> [T; 2] {
        let (_, _, _, q) = self.parts(phi);
        let area = cst::<T>(0.25) * T::pi() * self.piston_diameter * self.piston_diameter;
        let gas = cylinder_pressure * area;
        let s = (gas + self.reciprocating_mass * self.piston_acceleration(phi)) / q;
        let centripetal =
            self.rotating_mass * self.crank_radius * self.crank_speed * self.crank_speed;
        let (sin_pb, cos_pb) = (phi + self.rod_angle(phi)).sin_cos();
        [s - centripetal * cos_pb, -centripetal * sin_pb]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PI: f64 = core::f64::consts::PI;

    /// Seed 001's marine engine (crank radius 165 mm, rod 660 mm, bore
    /// 280 mm, 1000 rpm) with round masses.
    fn marine() -> CrankSlider<f64> {
        CrankSlider {
            crank_radius: 0.165,
            rod_length: 0.66,
            piston_diameter: 0.28,
            reciprocating_mass: 250.0,
            rotating_mass: 150.0,
            crank_speed: 1000.0 * 2.0 * PI / 60.0,
        }
    }

    /// `|a − b| ≤ tol |b|`.
    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs()
    }

    #[test]
    fn relative_speed_at_dead_centres() {
        // Closed forms; 1e-14 relative is a few ulps of the terms.
        let k = marine();
        let (w, l) = (k.crank_speed, k.rod_ratio());
        assert!(close(k.relative_speed(0.0), w * (1.0 + l), 1e-14));
        assert!(close(k.relative_speed(2.0 * PI), w * (1.0 + l), 1e-14));
        assert!(close(k.relative_speed(PI), w * (1.0 - l), 1e-14));
        assert!(close(k.relative_speed(3.0 * PI), w * (1.0 - l), 1e-14));
    }

    #[test]
    fn firing_tdc_gas_only_pushes_towards_the_small_end() {
        // PHYSICS.md §4: W = (+F_g, 0). Without masses the load is the gas
        // force exactly up to rounding of cos/sin at 2π (1e-12 relative, and
        // W_y below 1e-9 of F_g).
        let k = CrankSlider {
            reciprocating_mass: 0.0,
            rotating_mass: 0.0,
            ..marine()
        };
        let p = 150e5;
        let gas = p * PI * 0.28 * 0.28 / 4.0;
        let [wx, wy] = k.bearing_load(2.0 * PI, p);
        assert!(close(wx, gas, 1e-12), "{wx} vs {gas}");
        assert!(wy.abs() < 1e-9 * gas, "{wy}");
    }

    #[test]
    fn gas_exchange_tdc_inertia_loads_the_cap() {
        // PHYSICS.md §4: W_x = −(m_rec (1 + λ) + m_rot) R_c ω², W_y = 0 at
        // φ = 0 without gas; both exact in closed form (1e-14 relative).
        let k = marine();
        let expected = -(k.reciprocating_mass * (1.0 + k.rod_ratio()) + k.rotating_mass)
            * k.crank_radius
            * k.crank_speed
            * k.crank_speed;
        let [wx, wy] = k.bearing_load(0.0, 0.0);
        assert!(close(wx, expected, 1e-14), "{wx} vs {expected}");
        assert_eq!(wy, 0.0);
    }

    #[test]
    fn piston_acceleration_is_the_second_derivative_of_position() {
        // Central difference in φ with step h: truncation error
        // y''''h²/12 ≈ R_c ω² (1 + 4λ) h²/12 ≈ 1e-7 relative at h = 1e-3
        // rad, rounding error ε y/h² ≈ 1e-10 m / 1e-6 ≈ 1e-4 m/s² against
        // |a| ~ 1e3 m/s²: a 1e-5 relative tolerance of the peak covers both.
        let k = marine();
        let w2 = k.crank_speed * k.crank_speed;
        let h = 1e-3;
        let peak = k.piston_acceleration(0.0).abs();
        for i in 0..72 {
            let phi = f64::from(i) * 10.0 * PI / 180.0;
            let fd = (k.piston_position(phi + h) - 2.0 * k.piston_position(phi)
                + k.piston_position(phi - h))
                / (h * h)
                * w2;
            let a = k.piston_acceleration(phi);
            assert!((a - fd).abs() <= 1e-5 * peak, "φ = {phi}: {a} vs {fd}");
        }
    }

    #[test]
    fn rod_rate_is_the_derivative_of_rod_angle() {
        // Central difference: truncation β'''h²/6 ≈ λ h²/6 ≈ 4e-8 rad per rad
        // at h = 1e-3, rounding ε/h ≈ 2e-13: 1e-7 of ω (the rate's scale is
        // λ ω) covers both.
        let k = marine();
        let h = 1e-3;
        for i in 0..72 {
            let phi = f64::from(i) * 10.0 * PI / 180.0;
            let fd = (k.rod_angle(phi + h) - k.rod_angle(phi - h)) / (2.0 * h) * k.crank_speed;
            let r = k.rod_rate(phi);
            assert!(
                (r - fd).abs() <= 1e-7 * k.crank_speed,
                "φ = {phi}: {r} vs {fd}"
            );
        }
    }

    #[test]
    fn oil_hole_advances_with_the_crank_and_the_rod() {
        // θ_h = θ_h0 + φ + β, wrapped; exact at dead centres (β = 0) up to
        // rounding of 2π multiples (1e-12 rad).
        let k = marine();
        let t = k.oil_hole_angle(0.5, 2.0 * PI);
        assert!((t - 0.5).abs() < 1e-12, "{t}");
        let t = k.oil_hole_angle(-0.5, 0.0);
        assert!((t - (2.0 * PI - 0.5)).abs() < 1e-12, "{t}");
        let phi = 1.0;
        let t = k.oil_hole_angle(0.0, phi);
        assert!((t - (phi + k.rod_angle(phi))).abs() < 1e-12, "{t}");
        for i in 0..200 {
            let t = k.oil_hole_angle(0.3, f64::from(i) * 0.1 - 10.0);
            assert!((0.0..2.0 * PI).contains(&t), "{t}");
        }
    }

    #[test]
    fn validation() {
        let k = marine();
        assert_eq!(k.validate(), Ok(()));
        let bad = |k: CrankSlider<f64>, field| {
            assert_eq!(k.validate(), Err(KernelError::InvalidInput { field }));
        };
        bad(
            CrankSlider {
                crank_radius: 0.0,
                ..k
            },
            InputField::CrankRadius,
        );
        bad(
            CrankSlider {
                rod_length: 0.165,
                ..k
            },
            InputField::RodLength,
        );
        bad(
            CrankSlider {
                piston_diameter: f64::NAN,
                ..k
            },
            InputField::PistonDiameter,
        );
        bad(
            CrankSlider {
                reciprocating_mass: -1.0,
                ..k
            },
            InputField::ReciprocatingMass,
        );
        bad(
            CrankSlider {
                rotating_mass: -1.0,
                ..k
            },
            InputField::RotatingMass,
        );
        bad(
            CrankSlider {
                crank_speed: f64::INFINITY,
                ..k
            },
            InputField::CrankSpeed,
        );
        // Zero and negative speeds are valid (a motored or reversed crank).
        assert_eq!(
            CrankSlider {
                crank_speed: -1.0,
                ..k
            }
            .validate(),
            Ok(())
        );
    }

    #[test]
    fn f32_agrees_with_f64() {
        // Single precision: 1e-5 relative of the peak load (f32 ε ≈ 6e-8
        // times the cancellation in s − m_rot R ω² cos(φ + β), a factor ~ 10).
        let k = marine();
        let k32 = CrankSlider::<f32> {
            crank_radius: 0.165,
            rod_length: 0.66,
            piston_diameter: 0.28,
            reciprocating_mass: 250.0,
            rotating_mass: 150.0,
            crank_speed: k.crank_speed as f32,
        };
        assert_eq!(k32.validate(), Ok(()));
        let peak = k.bearing_load(0.0, 0.0)[0].abs();
        for i in 0..72 {
            let phi = f64::from(i) * 10.0 * PI / 180.0;
            let w = k.bearing_load(phi, 50e5);
            let w32 = k32.bearing_load(phi as f32, 50e5);
            for j in 0..2 {
                assert!(
                    (f64::from(w32[j]) - w[j]).abs() <= 1e-5 * peak,
                    "φ = {phi}: {w:?} vs {w32:?}"
                );
            }
        }
    }
}
