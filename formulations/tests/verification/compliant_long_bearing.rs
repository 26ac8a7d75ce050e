//! Infinitely long grooved journal bearing, rigid and with a Winkler (soft)
//! liner, against an independent one-dimensional reference derived here.
//!
//! No published compliant-bearing result with a fully specified steady
//! Winkler case was at hand, so the reference is the exact solution of the
//! one-dimensional compliant problem (the issue's fallback), computed in this
//! file in `f64` by shooting with a fine RK4 integration, and checked itself
//! against the closed-form (Sommerfeld-substitution) solution when rigid.
//!
//! # Case
//!
//! The seed-size bearing of `common` (D = 50 mm, c = 50 µm, μ = 0.01 Pa s,
//! 3000 rpm, L = D), journal displaced by `ε c` along θ = 0 (`ε = 0.6`, the
//! minimum gap at θ = 0), a flooded axial groove at the maximum gap θ_g = 180°
//! at `p_s = 2 bar`, and [`AxialBoundary::Sealed`] edges (`∂p/∂z = 0`), so
//! nothing varies along z and the film is that of an infinitely long bearing.
//! Grids `Nθ × 3`, `Nθ = 90, 180, 360, 720` (the groove is a node on all).
//!
//! # Derivation
//!
//! With `P = p/p_ref`, `p_ref = μ ω (R/c)²`, `H = h/c`, and θ increasing in
//! the journal's sense of rotation (`PHYSICS.md` §1: `U = R ω > 0` carries
//! the film towards increasing θ), the steady JFO film of §2 without axial
//! flow has the dimensionless circumferential flux (per unit length, over
//! `U c`)
//!
//! ```text
//! q = θ_f H/2 − H³ P'/12,        ' = d/dθ
//! ```
//!
//! constant round the bearing: with sealed edges nothing leaves, and in the
//! steady state nothing is stored, so the groove too supplies no net flow.
//! Call the constant `q = H*/2`. In the full film (`θ_f = 1`, `P ≥ 0`)
//!
//! ```text
//! (H³ P')' = 6 H'   ⇒   H³ P' = 6 (H − H*),
//! H = H_r(θ) + K P,  H_r = 1 − ε cos θ,  K = k p_ref / c
//! ```
//!
//! (`PHYSICS.md` §5 with the Winkler liner `δ = k p`, `k = t/E_eff` in m/Pa;
//! no asperity contact). In the cavitated zone `P = 0` and the liquid content
//! is transported, `θ_f H = H*`, which needs `H_r ≥ H*` there.
//!
//! * **Downstream of the groove** (full film from θ_g): integrate
//!   `P' = 6 (H − H*)/H³` from `P(θ_g) = P_s`. The pressure rises while
//!   `H > H*`, peaks where `H_r + K P = H*` (before the minimum gap) and
//!   falls while `H < H*`. The film ruptures where the pressure returns to
//!   zero with zero gradient, `P = P' = 0`, i.e. at `H_r(θ_c) = H*`: the
//!   Swift–Stieber condition, which is also the JFO rupture condition (at a
//!   rupture front the flux continuity `H*/2 = H/2 − H³P'/12` with
//!   `θ_f H = H*` forces `P' = 0`). Two conditions for the two unknowns
//!   `H*`, `θ_c`: with `H* = H_r(θ_c)` one unknown `θ_c` is left, fixed by
//!   `P(θ_g) = P_s` (the shooting below).
//! * **Cavitated zone** `θ_c … θ_r` (round through 360°): `P = 0`,
//!   `θ_f = H*/H_r`, the Couette flux `U c H*/2` carried back to the groove.
//! * **Upstream of the groove**: `P(θ_g) = P_s > 0` cannot border a
//!   cavity, so a full film reforms at a front `θ_r < θ_g`. The flux is
//!   still `H*/2` (stationary JFO front: the cavity's `θ_f H/2 = H*/2`
//!   equals the full film's flux), so integrate the same ODE backwards from
//!   `P(θ_g) = P_s` until `P = 0`: that is `θ_r`. `P'` is continuous through
//!   the groove (no net supply); at `θ_r` it jumps from 0 to `6(H_r − H*)/H_r³`.
//! * **Load** on the bore (`PHYSICS.md` §4, film only):
//!   `W = ∫ p n R L dθ = p_ref R L ∫_{θ_r}^{θ_c} P (cos θ, sin θ) dθ`, with
//!   the two integrals carried as extra RK4 states; the attitude angle is
//!   `φ = ∠e − ∠W = −atan2(W_y, W_x)` (displacement along θ = 0).
//!
//! The ODE is integrated with classic RK4 at `2π/46080` (a multiple of every
//! kernel grid, so kernel nodes are RK4 nodes); events (peak, front) are
//! located by bisection on a partial RK4 step. The shooting runs
//! **backwards from the rupture**: for a trial `θ_c`, `H* = H_r(θ_c)`,
//! integrate from `P(θ_c) = 0` back to the groove and bisect on the sign of
//! `P(θ_g) − P_s` (negative for a rupture just past the minimum gap,
//! positive just before the maximum gap), to 4e-15 rad. Forwards from the
//! groove (shooting on `H*` for `P = P' = 0`), the compliant film amplifies
//! perturbations on the way to the rupture (`∂P'/∂P = 6K(3H* − 2H)/H⁴ > 0`
//! on the loaded arc): the pressure at the trial rupture moves by 7e-5 per
//! 1e-13 of `H*` (observed), so a forward shot cannot meet `P(θ_c) = 0` in
//! `f64`; backwards the same modes decay. The
//! reference's own error is below 1e-10 relative (checked by halving the
//! step, and against the closed form when rigid: 1e-12).
//!
//! **Rigid closed form** (check of the integrator and shooting): with
//! `ψ = θ − π`, `H = 1 + ε cos ψ`, the Sommerfeld substitution gives
//! `I₁ = ∫₀^ψ dψ/H = (2/√(1−ε²)) atan2(√((1−ε)/(1+ε)) sin(ψ/2), cos(ψ/2))`,
//! `I₂ = ∫ 1/H² = (I₁ − ε sin ψ/H)/(1 − ε²)`,
//! `I₃ = ∫ 1/H³ = (3 I₂ − I₁ − ε sin ψ/H²)/(2 (1 − ε²))`,
//! and `P = P_s + 6 (I₂ − H* I₃)`; the rupture is `ψ_c = 2π − acos((H* − 1)/ε)`
//! with `P(ψ_c) = 0`, solved for `H*` by bisection.
//!
//! # What the kernel is compared on, and the tolerances
//!
//! Two cases: **rigid** (`k = 0`, [`Bearing::solve_position`]) and a
//! **Winkler liner** `k = t/E_eff = 0.75 mm / 250 MPa = 3e-12 m/Pa`
//! (`K = 0.0471`, `k p_max,rigid = 0.30 c`; the liner lowers the peak by
//! 31 %, from 4.969 to 3.415 MPa, and moves the rupture from 33.5° to
//! 56.6°), [`Bearing::solve_position_with`] with [`Compliance::Winkler`].
//! The kernel's deflection is checked against the Winkler law itself
//! (`|δ − k p| ≤ 1e-9 c` at every node: the partitioned iteration stops at
//! `max |C f − δ|/c ≤` the film tolerance 1e-10), and `Winkler { 0 }`
//! through the elastic path against the rigid solve (load to 1e-9).
//!
//! Per grid: the load components `W_x`, `W_y` (relative to `|W|`), the peak
//! pressure (vertex of the parabola through the largest node and its two
//! neighbours, relative; the largest node itself carries a sampling error
//! that depends on where the peak falls between nodes), the largest nodal
//! pressure error (relative to the peak), the rupture angle (sub-node: the
//! pressure vanishes quadratically there, so `√P` of the last two full
//! nodes is extrapolated linearly to zero) and the reformation front
//! (linear extrapolation of the first two full nodes), and the groove node's
//! pressure (`= p_s`: a Dirichlet node).
//!
//! The kernel's scheme (centred conductances and gap, upwinded content) is
//! second order in the full film; the rupture and the reformation front fall
//! between nodes, at a different fraction of a cell on each grid, so the
//! error is `O(Δθ²)` with a constant that varies from grid to grid (per-pair
//! observed orders between 0.95 and 3.7 for the rigid `W_x` and nodal error,
//! 1.1 … 3.0 for the Winkler `W_y`, which nearly cancels across θ = 0; the
//! rigid `W_y` and the Winkler peak are regular, 1.95 … 2.08 and 1.8 …
//! 2.2). The asserted tolerances are therefore:
//!
//! * on every grid, `error ≤ C Δθ²` (Δθ in rad) with a per-quantity,
//!   per-case `C` ([`Bounds`]) about 1.5 × the largest observed
//!   `error/Δθ²` (the constants are listed at [`RIGID_BOUNDS`] and
//!   [`WINKLER_BOUNDS`]);
//! * over the whole sequence, the observed order `log(e₉₀/e₇₂₀)/log 8 ≥ 1.8`
//!   for the load components, the peak and the nodal error (observed 1.87 …
//!   2.44);
//! * the Richardson extrapolation of the two finest grids,
//!   `(4 e₇₂₀ − e₃₆₀)/3`, within 3e-5 of the reference for `W_x`, `W_y`,
//!   peak (observed at most 1.5e-5: the irregular constants leave that
//!   much), and within 1e-6 for the regular quantity of each case (rigid
//!   `W_y`: observed 1.3e-7; Winkler peak: 2.4e-7), which pins the limit of
//!   the kernel's sequence on the reference to about 1e-7;
//! * rupture within `0.25 Δθ` and front within `0.1 Δθ` of the reference on
//!   every grid (observed 0.18 Δθ and 0.005 Δθ; the rupture estimate from
//!   two nodes of a quadratic touchdown is the cruder one);
//! * the two formulations solve the same discrete problem: their loads
//!   agree to 1e-8 relative on every grid (as in `agreement`; observed
//!   1e-15 … 9e-12).
//!
//! A 0.05 % change of the reference's eccentricity already fails the first
//! bound on the coarsest grid.
//!
//! [`Bearing::solve_position`]: bigend_kernel::bearing::Bearing::solve_position
//! [`Bearing::solve_position_with`]: bigend_kernel::bearing::Bearing::solve_position_with

use core::f64::consts::PI;

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{OperatingPoint, SteadySolution, SupplySpec};
use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, VISCOSITY, bearing, rel};

/// Eccentricity ratio, displacement along θ = 0 (minimum gap at θ = 0).
const EPS: f64 = 0.6;
/// Groove angle: the maximum gap.
const GROOVE: f64 = PI;
/// Supply pressure, Pa.
const SUPPLY: f64 = 2.0e5;
/// Bearing length, m (the load scales with it; the film is one-dimensional).
const LENGTH: f64 = DIAMETER;
/// Axial nodes (edges sealed: the three rows carry the same film).
const NZ: usize = 3;
/// The circumferential refinement sequence.
const GRIDS: [usize; 4] = [90, 180, 360, 720];
/// Reference RK4 steps per 2π: a multiple of every kernel grid.
const FINE: usize = 720 * 64;

/// Pressure scale `p_ref = μ ω (R/c)²` of the kernel at [`OMEGA`], Pa.
fn p_ref() -> f64 {
    let rc = DIAMETER / 2.0 / CLEARANCE;
    VISCOSITY * OMEGA * rc * rc
}

/// Load scale `p_ref R L`, N: `W = p_ref R L ∫ P n dθ`.
fn load_scale() -> f64 {
    p_ref() * DIAMETER / 2.0 * LENGTH
}

/// The one-dimensional problem, dimensionless (`P = p/p_ref`, `H = h/c`).
#[derive(Debug, Clone, Copy)]
struct LongBearing {
    /// Eccentricity ratio `ε` (displacement along θ = 0).
    eps: f64,
    /// Groove pressure `P_s`.
    supply: f64,
    /// Liner compliance `K = k p_ref / c`.
    compliance: f64,
    /// RK4 steps per 2π.
    steps: usize,
}

/// The reference solution (dimensionless, angles in rad, θ_g = π).
#[derive(Debug, Clone)]
struct Reference {
    /// Flux constant `H*` (`q = H*/2`).
    h_star: f64,
    /// Peak pressure.
    peak: f64,
    /// Its angle.
    peak_at: f64,
    /// Rupture angle θ_c (beyond 2π: past the minimum gap).
    rupture: f64,
    /// Reformation front θ_r (upstream of the groove).
    reformation: f64,
    /// `∫ P (cos θ, sin θ) dθ`.
    load: [f64; 2],
    /// Pressure at `θ_g + 2π j/steps`, `j = 0 … steps − 1` (0 in the cavity).
    samples: Vec<f64>,
}

/// `a + s b` for the RK4 states.
fn axpy3(a: [f64; 3], s: f64, b: [f64; 3]) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

impl LongBearing {
    /// Gap `H = H_r(θ) + K P`.
    fn gap(&self, th: f64, p: f64) -> f64 {
        1.0 - self.eps * th.cos() + self.compliance * p
    }

    /// Right-hand side of the full-film system: `P' = 6 (H − H*)/H³` and
    /// the load integrands `P cos θ`, `P sin θ`.
    fn rhs(&self, th: f64, y: [f64; 3], h_star: f64) -> [f64; 3] {
        let h = self.gap(th, y[0]);
        let (s, c) = th.sin_cos();
        [6.0 * (h - h_star) / (h * h * h), y[0] * c, y[0] * s]
    }

    /// One classic RK4 step of size `d` (negative: backwards).
    fn rk4(&self, th: f64, y: [f64; 3], d: f64, h_star: f64) -> [f64; 3] {
        let k1 = self.rhs(th, y, h_star);
        let k2 = self.rhs(th + d / 2.0, axpy3(y, d / 2.0, k1), h_star);
        let k3 = self.rhs(th + d / 2.0, axpy3(y, d / 2.0, k2), h_star);
        let k4 = self.rhs(th + d, axpy3(y, d, k3), h_star);
        core::array::from_fn(|i| y[i] + d / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// The root of `event` within one step `d` from `(th, y)` (where the
    /// event changes sign), by bisection on a partial RK4 step: the partial
    /// step and the state there.
    fn locate(
        &self,
        th: f64,
        y: [f64; 3],
        d: f64,
        h_star: f64,
        event: impl Fn(f64, [f64; 3]) -> f64,
    ) -> (f64, [f64; 3]) {
        let (mut lo, mut hi) = (0.0, d);
        let sign = event(th, y) > 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if (event(th + mid, self.rk4(th, y, mid, h_star)) > 0.0) == sign {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = 0.5 * (lo + hi);
        (s, self.rk4(th, y, s, h_star))
    }

    /// Integrates backwards from a trial rupture angle `theta_c` (where
    /// `P = P' = 0`, so `H* = H_r(θ_c)`) to the groove; returns
    /// `P(θ_g) − P_s` (−∞ if the gap closes on the way, which only a pressure
    /// far below zero does). With `out`, records `H*`, the rupture, the
    /// samples from the groove to the rupture, the peak and their load.
    ///
    /// Backwards, because forwards the compliant film amplifies
    /// perturbations on its way to the rupture (`∂P'/∂P = 6K(3H* − 2H)/H⁴
    /// > 0` over the loaded arc; the rupture pressure moves by 7e-5 per
    /// 1e-13 of `H*`): a forward shot on `H*` cannot meet `P(θ_c) = 0` in
    /// `f64`, while the backward integration damps the same perturbations.
    fn shoot_back(&self, theta_c: f64, mut out: Option<&mut Reference>) -> f64 {
        let d = 2.0 * PI / self.steps as f64;
        let h_star = 1.0 - self.eps * theta_c.cos();
        let slope = |th: f64, y: [f64; 3]| self.gap(th, y[0]) - h_star;
        // The last sample θ_g + m d at or before θ_c.
        let m = ((theta_c - GROOVE) / d).floor() as usize;
        let mut th = GROOVE + m as f64 * d;
        let mut y = self.rk4(theta_c, [0.0; 3], th - theta_c, h_star);
        if let Some(r) = out.as_deref_mut() {
            r.h_star = h_star;
            r.rupture = theta_c;
            r.samples.clear();
            r.samples.resize(self.steps, 0.0);
            r.samples[m] = y[0];
            (r.peak, r.peak_at) = (0.0, theta_c);
        }
        for j in (0..m).rev() {
            let y1 = self.rk4(th, y, -d, h_star);
            if !y1[0].is_finite() || self.gap(th - d, y1[0]) < 1e-3 {
                return f64::NEG_INFINITY;
            }
            if let Some(r) = out.as_deref_mut() {
                // Backwards the slope turns from negative (falling arc) to
                // positive (rising arc) at the peak.
                if slope(th, y) < 0.0 && slope(th - d, y1) >= 0.0 {
                    let (s, ys) = self.locate(th, y, -d, h_star, slope);
                    (r.peak, r.peak_at) = (ys[0], th + s);
                }
                r.samples[j] = y1[0];
            }
            (y, th) = (y1, th - d);
        }
        if let Some(r) = out {
            // Integrated backwards: ∫_{θ_g}^{θ_c} = −(the accumulated states).
            r.load = [-y[1], -y[2]];
        }
        y[0] - self.supply
    }

    /// Integrates backwards from the groove to the reformation front
    /// `P = 0`; adds the upstream load and fills the upstream samples.
    fn upstream(&self, r: &mut Reference) {
        let d = -2.0 * PI / self.steps as f64;
        let mut y = [self.supply, 0.0, 0.0];
        let mut th = GROOVE;
        r.reformation = GROOVE;
        if self.supply <= 0.0 {
            return;
        }
        for j in 1..self.steps {
            let y1 = self.rk4(th, y, d, r.h_star);
            if y1[0] <= 0.0 {
                let (s, ys) = self.locate(th, y, d, r.h_star, |_, y| y[0]);
                r.reformation = th + s;
                r.load[0] -= ys[1];
                r.load[1] -= ys[2];
                return;
            }
            (y, th) = (y1, th + d);
            assert_eq!(r.samples[self.steps - j], 0.0, "front overlaps the film");
            r.samples[self.steps - j] = y[0];
        }
        panic!("no reformation front upstream of the groove");
    }

    /// Shoots on the rupture angle `θ_c ∈ (2π, 3π)` (past the minimum gap):
    /// bisection on the sign of `P(θ_g) − P_s`, negative for a rupture just
    /// past the minimum gap (`H* = 1 − ε`: the film only rises towards θ_c)
    /// and positive just before the maximum gap; then records the solution.
    fn solve(&self) -> Reference {
        let (mut lo, mut hi) = (2.0 * PI + 1e-6, 3.0 * PI - 1e-6);
        assert!(self.shoot_back(lo, None) < 0.0, "bracket low");
        assert!(self.shoot_back(hi, None) > 0.0, "bracket high");
        while hi - lo > 4e-15 {
            let mid = 0.5 * (lo + hi);
            if self.shoot_back(mid, None) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut r = Reference {
            h_star: 0.0,
            peak: 0.0,
            peak_at: 0.0,
            rupture: 0.0,
            reformation: 0.0,
            load: [0.0; 2],
            samples: Vec::new(),
        };
        let at_groove = self.shoot_back(0.5 * (lo + hi), Some(&mut r));
        assert!(
            at_groove.abs() < 1e-11,
            "groove pressure off by {at_groove}"
        );
        self.upstream(&mut r);
        r
    }
}

impl Reference {
    /// Pressure at the nodes `θ_i = 2π i/n` of an `n`-node grid.
    fn at_nodes(&self, n: usize) -> Vec<f64> {
        let steps = self.samples.len();
        assert_eq!(steps % n, 0, "kernel nodes are RK4 nodes");
        let stride = steps / n;
        (0..n)
            .map(|i| self.samples[((i + n - n / 2) % n) * stride])
            .collect()
    }

    /// Load on the bore, N.
    fn load_si(&self) -> [f64; 2] {
        [self.load[0] * load_scale(), self.load[1] * load_scale()]
    }
}

/// The rigid long bearing in closed form (module docs): `H*`, rupture and
/// reformation angles, and the pressure at angle θ of the full film.
#[derive(Debug, Clone, Copy)]
struct ClosedForm {
    eps: f64,
    supply: f64,
    h_star: f64,
}

impl ClosedForm {
    /// `(I₁, I₂, I₃)` at `ψ = θ − π ∈ (−π, 2π)`.
    fn integrals(&self, psi: f64) -> (f64, f64, f64) {
        let e = self.eps;
        let b = 1.0 - e * e;
        let h = 1.0 + e * psi.cos();
        let i1 = 2.0 / b.sqrt()
            * (((1.0 - e) / (1.0 + e)).sqrt() * (psi / 2.0).sin()).atan2((psi / 2.0).cos());
        let i2 = (i1 - e * psi.sin() / h) / b;
        let i3 = (3.0 * i2 - i1 - e * psi.sin() / (h * h)) / (2.0 * b);
        (i1, i2, i3)
    }

    /// Full-film pressure at `θ ∈ (0, 3π)` (unwrapped: upstream of the
    /// groove below π, downstream above) for this `H*`.
    fn pressure(&self, th: f64) -> f64 {
        let (_, i2, i3) = self.integrals(th - PI);
        self.supply + 6.0 * (i2 - self.h_star * i3)
    }

    /// Rupture angle `θ_c ∈ (2π, 3π)` where `H_r = H*` past the minimum gap.
    fn rupture(&self) -> f64 {
        3.0 * PI - ((self.h_star - 1.0) / self.eps).acos()
    }

    /// Solves the rupture condition for `H*` by bisection.
    fn new(eps: f64, supply: f64) -> Self {
        let mut cf = Self {
            eps,
            supply,
            h_star: 0.0,
        };
        let at_rupture = |h_star: f64| {
            let cf = Self { h_star, ..cf };
            cf.pressure(cf.rupture())
        };
        let (mut lo, mut hi) = (1.0 - eps + 1e-9, 1.0 + eps - 1e-9);
        while hi - lo > 1e-15 {
            let mid = 0.5 * (lo + hi);
            if at_rupture(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        cf.h_star = 0.5 * (lo + hi);
        cf
    }
}

/// Liner thickness, m.
const LINER_THICKNESS: f64 = 0.75e-3;
/// Effective liner modulus, Pa (a soft polymer liner).
const LINER_MODULUS: f64 = 250e6;
/// Winkler compliance `k = t/E_eff`, m/Pa: `k p_max,rigid ≈ 0.3 c` here.
const LINER: f64 = LINER_THICKNESS / LINER_MODULUS;

/// The one-dimensional problem of the kernel case with liner compliance
/// `k` (m/Pa).
fn long_bearing(k: f64) -> LongBearing {
    LongBearing {
        eps: EPS,
        supply: SUPPLY / p_ref(),
        compliance: k * p_ref() / CLEARANCE,
        steps: FINE,
    }
}

/// What the kernel's film is compared on (module docs).
#[derive(Debug, Clone, Copy)]
struct Measures {
    /// Load on the bore, N.
    load: [f64; 2],
    /// Parabola-vertex peak pressure, Pa.
    peak: f64,
    /// Largest nodal pressure error over the reference peak.
    nodal: f64,
    /// Rupture angle, rad (beyond 2π).
    rupture: f64,
    /// Reformation front, rad.
    reformation: f64,
    /// The groove node's pressure, Pa.
    groove: f64,
}

/// Dimensionless pressure above which a node counts as full film in the
/// front estimates (the cavity holds pressures at the solver's precision,
/// ~1e-12, not exactly 0).
const FULL: f64 = 1e-9;

/// Measures the kernel's mid-row pressure `p` (dimensionless) on `n` nodes.
fn measure(sol: &SteadySolution<f64>, p: &[f64], reference: &Reference) -> Measures {
    let n = p.len();
    let dth = 2.0 * PI / n as f64;
    let at = |i: usize| p[i % n];
    let exact = reference.at_nodes(n);
    let nodal = p
        .iter()
        .zip(&exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / reference.peak;
    let top = (0..n).fold(0, |m, i| if p[i] > p[m] { i } else { m });
    let (a, b, c) = (at(top + n - 1), at(top), at(top + 1));
    let peak = b - (c - a) * (c - a) / (8.0 * (c - 2.0 * b + a));
    // Rupture: the last full node after the peak, then √P extrapolated.
    let mut i = top;
    while at(i + 1) > FULL {
        i += 1;
    }
    let (p0, p1) = (at(i + n - 1).sqrt(), at(i).sqrt());
    let rupture = (i as f64 + p1 / (p0 - p1)) * dth;
    // Reformation: the first full node before the groove, then linear.
    let ig = n / 2;
    let mut e = ig;
    while at(e + n - 1) > FULL {
        e -= 1;
    }
    let (q0, q1) = (at(e), at(e + 1));
    let reformation = (e as f64 - q0 / (q1 - q0)) * dth;
    Measures {
        load: sol.load,
        peak: peak * p_ref(),
        nodal,
        rupture: if rupture < PI {
            rupture + 2.0 * PI
        } else {
            rupture
        },
        reformation,
        groove: p[ig] * p_ref(),
    }
}

/// Kernel solve on `n × NZ` with a Winkler liner of compliance `k` (m/Pa;
/// 0: the rigid solve [`bigend_kernel::bearing::Bearing::solve_position`]):
/// the solution, the mid-row pressure, and for a liner the largest
/// `|δ − k p|/c` over the nodes (the Winkler law as the kernel applied it).
fn film<C: CavitationModel<f64>>(
    model: C,
    n: usize,
    k: f64,
) -> (SteadySolution<f64>, Vec<f64>, f64) {
    let groove = [SupplySpec::AxialGroove {
        angle: GROOVE,
        pressure: SUPPLY,
    }];
    let b = bearing(model, LENGTH, n, NZ, AxialBoundary::Sealed, &groove);
    let op = OperatingPoint::steady(OMEGA);
    let e = [EPS * CLEARANCE, 0.0];
    let elastic = Elastic {
        compliance: Compliance::Winkler { per_pressure: k },
        offset: None,
    };
    let mut ws = Workspace::with_memory(b.grid().len(), b.memory_with(&elastic));
    let (mut state, mut scratch) = ws.split();
    let s = if k == 0.0 {
        let rigid = b
            .solve_position(&op, e, &mut state, &mut scratch)
            .expect("steady solve converges");
        // A zero Winkler compliance through the elastic path is the rigid solve.
        let mut ws0 = Workspace::with_memory(b.grid().len(), b.memory_with(&elastic));
        let (mut state0, mut scratch0) = ws0.split();
        let zero = b
            .solve_position_with(&op, e, &elastic, &mut state0, &mut scratch0)
            .expect("zero-compliance solve converges")
            .solution;
        let d = (zero.load[0] - rigid.load[0]).hypot(zero.load[1] - rigid.load[1]);
        assert!(d <= 1e-9 * rigid.load_magnitude, "k = 0 differs by {d} N");
        rigid
    } else {
        let eq = b
            .solve_position_with(&op, e, &elastic, &mut state, &mut scratch)
            .expect("elastic steady solve converges");
        eprintln!(
            "{} {n}: {} elastic iterations, elastic residual {:.1e}",
            C::NAME,
            eq.balance.elastic_iterations,
            eq.balance.elastic_residual
        );
        assert!(eq.balance.elastic_iterations > 0);
        assert!(eq.balance.elastic_residual <= SolverSettings::<f64>::default().elastic_tolerance);
        eq.solution
    };
    for row in ws.pressure.chunks(NZ) {
        assert!(
            row.iter()
                .all(|v| rel(*v, row[1]) < 1e-9 || (v - row[1]).abs() < 1e-12),
            "sealed edges: the axial rows agree"
        );
    }
    let winkler = ws
        .pressure
        .iter()
        .zip(&ws.deflection)
        .map(|(p, d)| (d - k * p * p_ref()).abs() / CLEARANCE)
        .fold(0.0, f64::max);
    let p = (0..n).map(|i| ws.pressure[NZ * i + 1]).collect();
    (s, p, winkler)
}

/// Error constants `C` of `error ≤ C Δθ²` (module docs).
#[derive(Debug, Clone, Copy)]
struct Bounds {
    /// `W_x` relative to `|W|`.
    load_x: f64,
    /// `W_y` relative to `|W|`.
    load_y: f64,
    /// Peak pressure, relative.
    peak: f64,
    /// Largest nodal error over the peak.
    nodal: f64,
    /// Richardson-extrapolated errors of `W_x`, `W_y`, peak (not per `Δθ²`).
    richardson: [f64; 3],
}

/// Compares the kernel on [`GRIDS`] with `reference`, prints the table and
/// asserts the module's tolerances.
fn check_convergence(name: &str, reference: &Reference, films: &[Measures], bounds: Bounds) {
    let w = reference.load_si();
    let w_mag = w[0].hypot(w[1]);
    let attitude = |l: [f64; 2]| (-l[1].atan2(l[0])).to_degrees();
    eprintln!(
        "{name}: reference W = ({:.6}, {:.6}) N, attitude {:.6}°, peak {:.6} MPa at {:.4}°, rupture {:.5}°, front {:.5}°, H* {:.12}",
        w[0],
        w[1],
        attitude(w),
        reference.peak * p_ref() * 1e-6,
        reference.peak_at.to_degrees(),
        reference.rupture.to_degrees(),
        reference.reformation.to_degrees(),
        reference.h_star
    );
    let mut errors = Vec::new();
    for (&n, m) in GRIDS.iter().zip(films) {
        let dth = 2.0 * PI / n as f64;
        let e = [
            (m.load[0] - w[0]) / w_mag,
            (m.load[1] - w[1]) / w_mag,
            (m.peak - reference.peak * p_ref()) / (reference.peak * p_ref()),
            m.nodal,
        ];
        let d_rupture = (m.rupture - reference.rupture) / dth;
        let d_front = (m.reformation - reference.reformation) / dth;
        eprintln!(
            "{name} {n:>4}: W = ({:.6}, {:.6}) N, attitude {:.6}°, peak {:.6} MPa; errors W_x {:+.3e} W_y {:+.3e} peak {:+.3e} nodal {:.3e} (/Δθ²: {:.3} {:.3} {:.3} {:.3}); rupture {:+.4} Δθ, front {:+.4} Δθ",
            m.load[0],
            m.load[1],
            attitude(m.load),
            m.peak * 1e-6,
            e[0],
            e[1],
            e[2],
            e[3],
            e[0].abs() / (dth * dth),
            e[1].abs() / (dth * dth),
            e[2].abs() / (dth * dth),
            e[3] / (dth * dth),
            d_rupture,
            d_front,
        );
        let c = [bounds.load_x, bounds.load_y, bounds.peak, bounds.nodal];
        for (q, (err, c)) in ["W_x", "W_y", "peak", "nodal"].iter().zip(e.iter().zip(c)) {
            assert!(
                err.abs() <= c * dth * dth,
                "{name} {n}: {q} error {err:e} above {c} Δθ² = {:e}",
                c * dth * dth
            );
        }
        assert!(
            d_rupture.abs() <= 0.25,
            "{name} {n}: rupture off by {d_rupture} Δθ"
        );
        assert!(
            d_front.abs() <= 0.1,
            "{name} {n}: front off by {d_front} Δθ"
        );
        assert!(
            rel(m.groove, SUPPLY) < 1e-12,
            "{name} {n}: groove pressure {} Pa",
            m.groove
        );
        errors.push(e);
    }
    let (first, last) = (errors[0], errors[errors.len() - 1]);
    let span = (GRIDS[GRIDS.len() - 1] / GRIDS[0]) as f64;
    for (q, k) in [("W_x", 0), ("W_y", 1), ("peak", 2), ("nodal", 3)] {
        let order = (first[k] / last[k]).abs().ln() / span.ln();
        let pairs: Vec<String> = errors
            .windows(2)
            .map(|p| format!("{:.2}", (p[0][k] / p[1][k]).abs().log2()))
            .collect();
        eprintln!("{name}: {q} observed order {order:.3} over the sequence, per pair {pairs:?}");
        assert!(order >= 1.8, "{name}: {q} observed order {order}");
    }
    // Richardson extrapolation of the two finest grids, (4 e₇₂₀ − e₃₆₀)/3.
    let (coarse, fine) = (errors[errors.len() - 2], errors[errors.len() - 1]);
    for (q, k) in [("W_x", 0), ("W_y", 1), ("peak", 2)] {
        let e_rich = (4.0 * fine[k] - coarse[k]) / 3.0;
        eprintln!(
            "{name}: {q} Richardson error {e_rich:+.3e} (finest grid {:+.3e})",
            fine[k]
        );
        assert!(
            e_rich.abs() <= bounds.richardson[k],
            "{name}: {q} Richardson error {e_rich:e} above {}",
            bounds.richardson[k]
        );
    }
}

/// Both formulations agree on each grid (same discrete problem).
fn check_agreement(a: &[Measures], b: &[Measures]) {
    for (x, y) in a.iter().zip(b) {
        let w = x.load[0].hypot(x.load[1]);
        let d = (x.load[0] - y.load[0]).hypot(x.load[1] - y.load[1]) / w;
        eprintln!("formulations differ by {d:.2e} in load");
        assert!(d < 1e-8, "formulations differ by {d:e} in load");
    }
}

/// The rigid bounds: about 1.5 × the largest observed `error/Δθ²`.
/// Rigid: observed maxima of `error/Δθ²` over both formulations and the
/// four grids 0.216 (`W_x`, at 360), 0.078 (`W_y`), 0.171 (peak, at 360),
/// 0.285 (nodal, at 360); Richardson errors observed 1.5e-5 (`W_x`),
/// 1.3e-7 (`W_y`, the regular one), 5.4e-6 (peak).
const RIGID_BOUNDS: Bounds = Bounds {
    load_x: 0.33,
    load_y: 0.12,
    peak: 0.26,
    nodal: 0.43,
    richardson: [3e-5, 1e-6, 3e-5],
};

/// The kernel's films on [`GRIDS`] with liner compliance `k` (m/Pa), measured.
fn sequence<C: CavitationModel<f64> + Copy>(
    model: C,
    k: f64,
    reference: &Reference,
) -> Vec<Measures> {
    GRIDS
        .iter()
        .map(|&n| {
            let (s, p, winkler) = film(model, n, k);
            eprintln!("{} {n}: largest |δ − k p|/c {winkler:.2e}", C::NAME);
            // The elastic iteration stops at max |C f − δ|/c ≤ elastic_tolerance.
            let tolerance = bigend_kernel::film::SolverSettings::<f64>::default().elastic_tolerance;
            assert!(winkler <= tolerance, "Winkler law off by {winkler:e} c");
            measure(&s, &p, reference)
        })
        .collect()
}

#[test]
fn rigid_reference_matches_the_closed_form() {
    let lb = long_bearing(0.0);
    let r = lb.solve();
    let cf = ClosedForm::new(lb.eps, lb.supply);
    eprintln!(
        "H* shooting {:.15}, closed form {:.15}",
        r.h_star, cf.h_star
    );
    assert!((r.h_star - cf.h_star).abs() < 1e-12, "H*");
    assert!((r.rupture - cf.rupture()).abs() < 1e-9, "rupture");
    // The pressure at every sample: θ = θ_g + j d ∈ [π, 3π); full film
    // downstream up to the rupture and upstream from the front (θ − 2π).
    let d = 2.0 * PI / lb.steps as f64;
    let mut worst: f64 = 0.0;
    for (j, &p) in r.samples.iter().enumerate() {
        let th = GROOVE + j as f64 * d;
        let exact = if th <= r.rupture {
            cf.pressure(th)
        } else if th - 2.0 * PI >= r.reformation {
            cf.pressure(th - 2.0 * PI)
        } else {
            0.0
        };
        worst = worst.max((p - exact).abs());
    }
    eprintln!("largest sample difference {worst:e} (peak {})", r.peak);
    assert!(worst < 1e-10 * r.peak, "samples vs closed form {worst:e}");
}

#[test]
fn complementarity_and_p_theta_rigid_converge_to_the_reference() {
    let reference = long_bearing(0.0).solve();
    let a = sequence(Complementarity::new(), 0.0, &reference);
    let b = sequence(PTheta::default(), 0.0, &reference);
    check_convergence("complementarity rigid", &reference, &a, RIGID_BOUNDS);
    check_convergence("p-theta rigid", &reference, &b, RIGID_BOUNDS);
    check_agreement(&a, &b);
}

#[test]
fn winkler_reference_satisfies_the_ode_and_tends_to_the_rigid_one() {
    let rigid = long_bearing(0.0).solve();
    let lb = long_bearing(LINER);
    let r = lb.solve();
    let w = r.load_si();
    eprintln!(
        "Winkler k = {LINER:e} m/Pa (K = {:.5}): H* {:.12}, peak {:.6} MPa (rigid {:.6}, k p_max/c = {:.3}), rupture {:.5}°, front {:.5}°, W ({:.4}, {:.4}) N (rigid ({:.4}, {:.4}))",
        lb.compliance,
        r.h_star,
        r.peak * p_ref() * 1e-6,
        rigid.peak * p_ref() * 1e-6,
        lb.compliance * rigid.peak,
        r.rupture.to_degrees(),
        r.reformation.to_degrees(),
        w[0],
        w[1],
        rigid.load_si()[0],
        rigid.load_si()[1],
    );
    // The liner is soft enough to matter.
    assert!(
        r.peak < 0.85 * rigid.peak,
        "peak {} vs rigid {}",
        r.peak,
        rigid.peak
    );
    // Rupture where the rigid gap equals H* (P = P' = 0 there).
    assert!((1.0 - EPS * r.rupture.cos() - r.h_star).abs() < 1e-12);
    // The ODE: constant flux H/2 − H³P'/12 = H*/2 through the full film,
    // P' by centred differences of the samples (error d² P'''/6).
    let d = 2.0 * PI / lb.steps as f64;
    let mut worst: f64 = 0.0;
    for j in 1..lb.steps - 1 {
        let (a, b, c) = (r.samples[j - 1], r.samples[j], r.samples[j + 1]);
        if a > 0.0 && b > 0.0 && c > 0.0 {
            let th = GROOVE + j as f64 * d;
            let h = lb.gap(th, b);
            let q = h / 2.0 - h * h * h * (c - a) / (2.0 * d) / 12.0;
            worst = worst.max((q - r.h_star / 2.0).abs());
        }
    }
    eprintln!("largest flux defect {worst:e}");
    assert!(worst < 1e-8, "flux defect {worst:e}");
    // Halving the RK4 step changes nothing that matters.
    let half = LongBearing {
        steps: 2 * FINE,
        ..lb
    }
    .solve();
    for (a, b, q) in [
        (r.h_star, half.h_star, "H*"),
        (r.peak, half.peak, "peak"),
        (r.load[0], half.load[0], "W_x"),
        (r.load[1], half.load[1], "W_y"),
    ] {
        eprintln!("{q}: {a} vs {b} at half the step: {:e}", rel(a, b));
        assert!(rel(a, b) < 1e-10, "{q}: {a} vs {b} at half the step");
    }
    // k → 0: the compliant reference tends to the rigid one, linearly in k.
    let peak_shift = |k: f64| long_bearing(k).solve().peak - rigid.peak;
    let (s3, s4) = (peak_shift(LINER * 1e-3), peak_shift(LINER * 1e-4));
    eprintln!("peak shift at k/1000 {s3:e}, k/10000 {s4:e}");
    assert!(s3 < 0.0 && s4 < 0.0, "a compliant liner lowers the peak");
    assert!(
        rel(s3 / s4, 10.0) < 0.01,
        "first order in k: ratio {}",
        s3 / s4
    );
    assert!(s4.abs() < 1e-4 * rigid.peak);
}

/// Winkler: observed maxima of `error/Δθ²` 0.144 (`W_x`, at 360), 0.038
/// (`W_y`, at 360), 0.049 (peak, at 90), 0.287 (nodal, at 360); Richardson
/// errors observed 1.9e-6 (`W_x`), 1.9e-6 (`W_y`, small and irregular:
/// `W_y` nearly cancels between the two sides of θ = 0), 2.4e-7 (peak, the
/// regular one).
const WINKLER_BOUNDS: Bounds = Bounds {
    load_x: 0.22,
    load_y: 0.06,
    peak: 0.075,
    nodal: 0.43,
    richardson: [3e-5, 3e-5, 1e-6],
};

#[test]
fn complementarity_and_p_theta_winkler_converge_to_the_reference() {
    let reference = long_bearing(LINER).solve();
    let a = sequence(Complementarity::new(), LINER, &reference);
    let b = sequence(PTheta::default(), LINER, &reference);
    check_convergence("complementarity Winkler", &reference, &a, WINKLER_BOUNDS);
    check_convergence("p-theta Winkler", &reference, &b, WINKLER_BOUNDS);
    check_agreement(&a, &b);
}
