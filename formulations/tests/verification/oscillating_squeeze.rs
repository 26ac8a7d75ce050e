//! Oscillating squeeze between parallel surfaces with film rupture and
//! reformation, against its exact solution: the oscillatory squeeze-flow test
//! of Ausas, Jai & Buscaglia (2009), with dimensionless parameters of our own.
//!
//! ## Problem
//!
//! A uniform gap `H(τ) = 1 − a cos τ` (`a = ½`) oscillates between two
//! flooded lines at pressure `P_a` a distance `ℓ = π` apart; nothing slides.
//! In the kernel's dimensionless form (`Ω = 0`, `τ = ω_ref t`) the film obeys
//!
//! ```text
//! ∂x(H³ ∂x P) = 12 ∂τ(θ H),   P ≥ 0,  θ ≤ 1,  P (1 − θ) = 0,   P(0) = P(ℓ) = P_a.
//! ```
//!
//! It is made one-dimensional in the kernel without going through
//! `Bearing` (whose gap comes from the journal position): a hand-built
//! [`FilmProblem`] on an `Nθ × 3` grid with sealed axial edges (all rows
//! identical), a uniform gap slice `H(τ_n)`, two flooded axial grooves at
//! `θ = 0` and `θ = π` (pressure `P_a`) that cut the ring into two identical
//! cells `x ∈ [0, π]` (`x` the shell angle; `θ` below is the film
//! content), and one backward-Euler step per time level with
//! `content_old` from [`liquid_content`]. The test starts at `τ = 0`
//! (smallest gap, `Ḣ = 0`: full film at `P = P_a`, which is on the periodic
//! solution) and runs one period.
//!
//! ## Exact solution (derivation)
//!
//! By symmetry take the half cell `0 ≤ x ≤ ℓ/2`. The volume flux is
//! `q = −H³ ∂x P/12`, mass conservation `∂τ(θH) + ∂x q = 0`.
//!
//! * **Full film.** `H³ P'' = 12 Ḣ`, so with `κ = 12 Ḣ/H³`:
//!   `P = P_a + κ (x² − ℓ x)/2`. While the gap closes (`κ < 0`) the pressure
//!   peaks at the centre, `P_a + |κ| ℓ²/8`. While it opens the centre pressure
//!   `P_a − κ ℓ²/8` falls, and the film ruptures there at the time `τ_i` with
//!   `κ ℓ²/8 = P_a`.
//! * **Cavity** `Σ(τ) < x ≤ ℓ/2`: `P = 0`, no flux, so the content
//!   `m = θ H` of each point is frozen. In the film `0 ≤ x ≤ Σ`,
//!   `P = P_a + β x + κ x²/2` with `P(Σ) = 0`, `β = −(P_a + κ Σ²/2)/Σ`.
//! * **Moving boundary.** Mass across `x = Σ(τ)`:
//!   `(m_c − H) Σ̇ = H³ P'(Σ⁻)/12`, `m_c` the cavity content just beyond `Σ`.
//!   - *Rupture* (`Σ̇ < 0`, the cavity eats into the film): the content left
//!     behind is `m_c = H`, so `P'(Σ) = 0`, i.e. `κ Σ²/2 = P_a`:
//!     `Σ_r(τ) = √(2 P_a/κ)`, which holds while `Σ_r` decreases, i.e. from
//!     `τ_i` to the time `τ_p` of largest `κ`
//!     (`cos τ_p = (√(1 + 24a²) − 1)/(4a)`). A point `x` ruptured at
//!     `s(x) = Σ_r⁻¹(x)` keeps `m(x) = H(s(x))`.
//!   - *Reformation* (`τ > τ_p`, the film refills the cavity): with the
//!     half-cell volume `V = Σ H + ∫_Σ^{ℓ/2} m dx` the boundary condition is
//!     the volume balance `V̇ = q(0) = H³ P_a/(12 Σ) + Ḣ Σ/2`. Writing the
//!     front as `Σ = Σ_r(s)` with its rupture time `s`, integration by parts
//!     gives `V = Σ_r(s) (H(τ) − H(s)) + F(s)`,
//!     `F(s) = H(τ_i) ℓ/2 + ∫_{τ_i}^{s} Ḣ Σ_r dτ'` (the volume of the rupture
//!     phase at time `s`), strictly decreasing in `s` while `H(τ) > H(s)`;
//!     this is the jump condition integrated,
//!     `Σ̇ = (H³ P_a/Σ − 6 Ḣ Σ)/(12 (H − m_c))`, written without its 0/0 at
//!     `τ_p`, where the front starts from rest (`P'(Σ) = 0`, `m_c = H`).
//!     So `V` is integrated in time (RK4) and `s`, hence `Σ`, is recovered by
//!     bisection; the cavity is gone (time `τ_c`) when `V` reaches the
//!     full-film volume `H ℓ/2`.
//!
//! The reference is this ODE, integrated to about 10⁻⁶ in `Σ` just after
//! `τ_p` (where the front starts from rest) and 10⁻⁸ elsewhere, independent
//! of the kernel discretisation and of both formulations. With `a = ½`,
//! `P_a = 4`: `τ_i = 0.0681`, `τ_p = 0.6043` (`Σ = 0.693`), closure
//! `τ_c = 2.948`, before the gap starts to close; the closing half period is
//! full film, with the peak pressure `P_a + 1.5 π² max|Ḣ|/H³ ≈ 24.6`.
//!
//! ## Error measures and tolerances
//!
//! On `Nθ = 400` (`Δx = π/200`) with 400 steps per period (`Δτ = Δx`), at
//! every step `τ_n`:
//!
//! * **Cavity boundary.** In each of the four half cells the front is placed
//!   midway between the last full node and the first node with `r > 10⁻⁶`
//!   (`ℓ/2` when there is none). Error `max_n |Σ_num − Σ|`: tolerance
//!   `6 Δx` over the period and `1.5 Δx` over the reformation phase. The
//!   front is resolved to `Δx/2`, and backward Euler lags a moving front by
//!   about `|Σ̇| Δτ`: at inception the rupture front leaves the centre at
//!   `|Σ̇| ≈ 6–10`, up to 10 `Δx` per step (observed 4.3 `Δx`, at the step
//!   after inception), while the reformation front moves at `Σ̇ ≤ 0.64`
//!   (observed 0.7 `Δx`).
//! * **Cavity life.** The first step with a cavity and the first step after
//!   it without one, against `τ_i` and `τ_c`: within 2 steps (observed
//!   +0.7 and +0.3).
//! * **Pressure.** `max_n max_k |P_k − P(x_k, τ_n)|` relative to the peak
//!   pressure, tolerance 3 %, outside the *closure window*: when the two
//!   fronts meet at the centre the incompressible film's pressure jumps there
//!   from 0 to `P_a − κ ℓ²/8 ≈ 3.6` within no time, so on the steps where the
//!   numerical and the exact film disagree on whether the cavity is closed
//!   (and one step either side) the pointwise error is of order one; those
//!   steps are covered by the cavity-life measure. Elsewhere the error is
//!   that of first-order time stepping (the backward-Euler squeeze term is
//!   the secant slope over the step, about `Ḣ(τ_n − Δτ/2)`): observed 1.9 %,
//!   at the end of the period where `κ` changes fastest, 0.94 % with
//!   `Δτ`, `Δx` halved.
//! * **Peak pressure** over the period, relative: tolerance 2 % (observed
//!   0.96 %, first order in `Δτ`).
//! * **Liquid volume** of the ring (trapezoidal sum `Σ θ H Δx` over a row)
//!   against `4 V`, relative to the full-film volume: tolerance 0.5 %
//!   (observed 0.24 %, first order).
//!
//! Both formulations solve the same discrete equations, so their errors agree
//! to the film tolerance.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::film::{
    FilmFields, FilmProblem, PairFunction, SolverSettings, TimeTerm, liquid_content, residual_norms,
};
use bigend_kernel::grid::{AxialBoundary, Grid};
use bigend_kernel::models::CavitationModel;
use bigend_kernel::supply::{SupplyRegion, SupplyShape};
use bigend_kernel::workspace::OwnedMemory;

use core::f64::consts::{FRAC_PI_2, PI};

/// Gap amplitude `a` in `H = 1 − a cos τ`.
const AMPLITUDE: f64 = 0.5;
/// Pressure of the flooded lines, dimensionless.
const SUPPLY_PRESSURE: f64 = 4.0;
/// Half cell length `ℓ/2`.
const HALF: f64 = FRAC_PI_2;
/// Intervals of the table of `F(s)` over the rupture phase.
const RUPTURE_TABLE: usize = 4_000;
/// RK4 steps of the reformation ODE over `[τ_p, 2π]`.
const REFORMATION_STEPS: usize = 20_000;
/// Void fraction above which a node counts as cavitated.
const CAVITATED: f64 = 1e-6;

fn gap(tau: f64) -> f64 {
    1.0 - AMPLITUDE * tau.cos()
}

fn gap_rate(tau: f64) -> f64 {
    AMPLITUDE * tau.sin()
}

/// `κ = 12 Ḣ/H³`.
fn kappa(tau: f64) -> f64 {
    12.0 * gap_rate(tau) / gap(tau).powi(3)
}

/// Quasi-static rupture position `Σ_r = √(2 P_a/κ)`.
fn rupture_front(tau: f64) -> f64 {
    (2.0 * SUPPLY_PRESSURE / kappa(tau)).sqrt()
}

/// Bisection for a root of `f` in `[lo, hi]` (`f(lo)`, `f(hi)` of opposite sign).
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let f_lo = f(lo);
    assert!(
        f_lo * f(hi) <= 0.0,
        "bisection bracket [{lo}, {hi}] does not bracket a root"
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The exact solution of the module docs, on one period `τ ∈ [0, 2π)`.
struct Exact {
    /// Rupture time `τ_i`.
    tau_i: f64,
    /// End of the rupture phase (largest `κ`), `τ_p`.
    tau_p: f64,
    /// Cavity closure `τ_c`.
    tau_c: f64,
    /// `F(s)` on a uniform grid of `s ∈ [τ_i, τ_p]`.
    f_table: Vec<f64>,
    /// Half-cell volume `V(τ)` on a uniform grid of `τ ∈ [τ_p, τ_c]`.
    v_table: Vec<f64>,
}

impl Exact {
    fn new() -> Self {
        let a = AMPLITUDE;
        let tau_p = (((1.0 + 24.0 * a * a).sqrt() - 1.0) / (4.0 * a)).acos();
        // κ ℓ²/8 = P_a with ℓ = π.
        let tau_i = bisect(1e-12, tau_p, |t| kappa(t) * PI * PI / 8.0 - SUPPLY_PRESSURE);
        // F(s) by cumulative Simpson on a fine grid.
        let n_s = RUPTURE_TABLE;
        let ds = (tau_p - tau_i) / n_s as f64;
        let integrand = |t: f64| gap_rate(t) * rupture_front(t);
        let mut f_table = Vec::with_capacity(n_s + 1);
        let mut acc = gap(tau_i) * HALF;
        f_table.push(acc);
        for k in 0..n_s {
            let t0 = tau_i + k as f64 * ds;
            acc += ds / 6.0 * (integrand(t0) + 4.0 * integrand(t0 + 0.5 * ds) + integrand(t0 + ds));
            f_table.push(acc);
        }
        let mut exact = Self {
            tau_i,
            tau_p,
            tau_c: 2.0 * PI,
            f_table,
            v_table: Vec::new(),
        };
        // Reformation: V̇ = H³ P_a/(12 Σ) + Ḣ Σ/2 by RK4 until V = H ℓ/2.
        let n_t = REFORMATION_STEPS;
        let dt = (2.0 * PI - tau_p) / n_t as f64;
        let rate = |ex: &Self, t: f64, v: f64| {
            let sigma = ex.front_from_volume(t, v);
            gap(t).powi(3) * SUPPLY_PRESSURE / (12.0 * sigma) + gap_rate(t) * sigma / 2.0
        };
        let mut v = exact.f(tau_p);
        let mut table = vec![v];
        for k in 0..n_t {
            let t = tau_p + k as f64 * dt;
            let full = |t: f64| gap(t) * HALF;
            let k1 = rate(&exact, t, v);
            let k2 = rate(
                &exact,
                t + 0.5 * dt,
                (v + 0.5 * dt * k1).min(full(t + 0.5 * dt)),
            );
            let k3 = rate(
                &exact,
                t + 0.5 * dt,
                (v + 0.5 * dt * k2).min(full(t + 0.5 * dt)),
            );
            let k4 = rate(&exact, t + dt, (v + dt * k3).min(full(t + dt)));
            let v_new = v + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if v_new >= full(t + dt) {
                // Closure within this step: linear interpolation of V − H ℓ/2.
                let (g0, g1) = (v - full(t), v_new - full(t + dt));
                exact.tau_c = t + dt * g0 / (g0 - g1);
                table.push(full(t + dt));
                break;
            }
            v = v_new;
            table.push(v);
        }
        assert!(
            exact.tau_c < 2.0 * PI,
            "the cavity closes within the period"
        );
        exact.v_table = table;
        exact
    }

    /// `F(s)` by linear interpolation in the table.
    fn f(&self, s: f64) -> f64 {
        let n = self.f_table.len() - 1;
        let u = ((s - self.tau_i) / (self.tau_p - self.tau_i) * n as f64).clamp(0.0, n as f64);
        let k = (u.floor() as usize).min(n - 1);
        let w = u - k as f64;
        (1.0 - w) * self.f_table[k] + w * self.f_table[k + 1]
    }

    /// Front `Σ` in the reformation phase from the half-cell volume `v` at `τ`.
    fn front_from_volume(&self, tau: f64, v: f64) -> f64 {
        let h = gap(tau);
        if v >= h * HALF {
            return HALF;
        }
        // G(s) = Σ_r(s) (H − H(s)) + F(s) decreases in s while H(s) < H:
        // bracket up to τ_p, or up to the rupture time whose gap equals H.
        let hi = if h >= gap(self.tau_p) {
            self.tau_p
        } else {
            bisect(self.tau_i, self.tau_p, |s| gap(s) - h)
        };
        let g = |s: f64| rupture_front(s) * (h - gap(s)) + self.f(s) - v;
        if g(hi) > 0.0 {
            // Just after τ_p, G is flat in s and V may fall a rounding error
            // below G(τ_p): the front is still at Σ_r(τ_p).
            assert!(
                hi == self.tau_p && g(hi) < 1e-7,
                "cavity content never exceeds the gap (scenario assumption)"
            );
            return rupture_front(self.tau_p);
        }
        let s = bisect(self.tau_i, hi, g);
        rupture_front(s).min(HALF)
    }

    /// Half-cell volume at `τ` in the reformation phase.
    fn volume_reformation(&self, tau: f64) -> f64 {
        let n = self.v_table.len() - 1;
        let dt = (2.0 * PI - self.tau_p) / REFORMATION_STEPS as f64;
        let u = ((tau - self.tau_p) / dt).clamp(0.0, n as f64);
        let k = (u.floor() as usize).min(n - 1);
        let w = u - k as f64;
        (1.0 - w) * self.v_table[k] + w * self.v_table[k + 1]
    }

    /// Cavity boundary `Σ(τ)` in the half cell (`ℓ/2` without a cavity).
    fn front(&self, tau: f64) -> f64 {
        let t = tau.rem_euclid(2.0 * PI);
        if t <= self.tau_i || t >= self.tau_c {
            HALF
        } else if t <= self.tau_p {
            rupture_front(t).min(HALF)
        } else {
            self.front_from_volume(t, self.volume_reformation(t))
        }
    }

    /// Half-cell liquid volume `V(τ)`.
    fn volume(&self, tau: f64) -> f64 {
        let t = tau.rem_euclid(2.0 * PI);
        if t <= self.tau_i || t >= self.tau_c {
            gap(t) * HALF
        } else if t <= self.tau_p {
            self.f(t)
        } else {
            self.volume_reformation(t)
        }
    }

    /// Pressure at cell coordinate `x ∈ [0, π]`.
    fn pressure(&self, x: f64, tau: f64) -> f64 {
        let k = kappa(tau);
        let sigma = self.front(tau);
        if sigma >= HALF {
            return SUPPLY_PRESSURE + 0.5 * k * (x * x - PI * x);
        }
        let y = x.min(PI - x);
        if y >= sigma {
            return 0.0;
        }
        let beta = -(SUPPLY_PRESSURE + 0.5 * k * sigma * sigma) / sigma;
        (SUPPLY_PRESSURE + beta * y + 0.5 * k * y * y).max(0.0)
    }
}

/// Errors of one run against the exact solution (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct Errors {
    /// `max_n |Σ_num − Σ|` over the four half cells, in units of `Δx`.
    pub front: f64,
    /// When (`τ`).
    pub front_at: f64,
    /// The same over the reformation phase (`τ ≥ τ_p`) only.
    pub front_reformation: f64,
    /// Error of the first step with a cavity and of the first step after it
    /// without one, against `τ_i` and `τ_c`, in steps.
    pub life: (f64, f64),
    /// Largest nodal pressure error relative to the peak pressure, outside
    /// the closure window (see the module docs).
    pub pressure: f64,
    /// Where and when: `(x, τ)`.
    pub pressure_at: (f64, f64),
    /// Relative error of the peak pressure over the period.
    pub peak: f64,
    /// Largest ring-volume error relative to the full-film volume.
    pub volume: f64,
    /// Largest film-solver iteration count of a step, and the total.
    pub iterations: (u32, u64),
}

/// Runs one period on an `nt × 3` grid with `steps` backward-Euler steps.
fn run<C: CavitationModel<f64>>(model: C, exact: &Exact, nt: usize, steps: usize) -> Errors {
    assert_eq!(nt % 4, 0, "nodes at the grooves and the cell centres");
    let grid = Grid::new(nt, 3, 1.0, AxialBoundary::Sealed).expect("grid");
    let n = grid.len();
    let nz = grid.n_z();
    let dx = grid.d_theta();
    let supplies = [0.0, PI].map(|angle| SupplyRegion {
        shape: SupplyShape::AxialGroove { angle },
        pressure: SUPPLY_PRESSURE,
    });
    let mut p = vec![SUPPLY_PRESSURE; n];
    let mut r = vec![0.0; n];
    let mut h = vec![gap(0.0); n];
    let mut content = vec![0.0; n];
    let mut memory = OwnedMemory::new(model.memory(&grid));
    let dt = 2.0 * PI / steps as f64;
    let (mut front, mut front_at, mut front_reformation) = (0.0f64, 0.0f64, 0.0f64);
    let mut volume = 0.0f64;
    let mut iterations = (0u32, 0u64);
    let (mut peak_num, mut peak_exact) = (0.0f64, 0.0f64);
    // Per step: cavity present, largest pressure error and where.
    let mut cavity = Vec::with_capacity(steps + 1);
    let mut p_err = Vec::with_capacity(steps + 1);
    cavity.push(false);
    p_err.push((0.0, 0.0));
    let quarter = nt / 4;
    for step in 1..=steps {
        let tau = step as f64 * dt;
        liquid_content(None, &h, &r, &mut content);
        h.fill(gap(tau));
        let problem = FilmProblem {
            grid: &grid,
            supplies: &supplies,
            ambient: 0.0,
            gap: &h,
            speed: 0.0,
            time: TimeTerm::backward_euler(dt, &content),
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        let report = model
            .solve(
                &problem,
                &mut FilmFields {
                    pressure: &mut p,
                    void_fraction: &mut r,
                },
                memory.borrow(),
            )
            .unwrap_or_else(|e| panic!("{}: step {step}: {e}", C::NAME));
        let norms = residual_norms(&problem, &p, &r, PairFunction::FischerBurmeister);
        let (mass, comp) = (norms.mass, norms.complementarity);
        assert!(mass <= 1e-10 && comp <= 1e-10, "converged step");
        iterations.0 = iterations.0.max(report.iterations);
        iterations.1 += u64::from(report.iterations);
        // All rows are identical; measure on the middle one.
        let at = |i: usize| grid.index(i % nt, 1);
        for row in 0..nz {
            for i in 0..nt {
                let d = (p[grid.index(i, row)] - p[at(i)]).abs();
                assert!(d <= 1e-8 * SUPPLY_PRESSURE.max(p[at(i)]), "rows agree");
            }
        }
        // Fronts of the four half cells, each measured from its groove.
        let sigma = exact.front(tau);
        for half in 0..4 {
            let node = |m: usize| -> usize {
                // m = 0 at the groove, m = quarter at the cell centre.
                let base = (half / 2) * 2 * quarter;
                if half % 2 == 0 {
                    base + m
                } else {
                    base + 2 * quarter - m
                }
            };
            let first = (1..=quarter).find(|&m| r[at(node(m))] > CAVITATED);
            let num = first.map_or(HALF, |m| (m as f64 - 0.5) * dx);
            let err = (num - sigma).abs() / dx;
            if err > front {
                (front, front_at) = (err, tau);
            }
            if tau >= exact.tau_p {
                front_reformation = front_reformation.max(err);
            }
        }
        cavity.push((0..nt).any(|i| r[at(i)] > CAVITATED));
        let mut vol = 0.0;
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..nt {
            let k = at(i);
            vol += (1.0 - r[k]) * h[k] * dx;
            let x = grid.theta(i) % PI;
            let pe = exact.pressure(x, tau);
            if (p[k] - pe).abs() > worst.0 {
                worst = ((p[k] - pe).abs(), x);
            }
            peak_num = peak_num.max(p[k]);
            peak_exact = peak_exact.max(pe);
        }
        p_err.push(worst);
        let v_exact = 4.0 * exact.volume(tau);
        volume = volume.max((vol - v_exact).abs() / (2.0 * PI * gap(tau)));
    }
    // Cavity life in steps, and the closure window: the steps on which the
    // numerical and the exact film disagree on whether the cavity is closed,
    // and one step either side.
    let first_cavity = cavity.iter().position(|c| *c).expect("a cavity forms");
    let closure = first_cavity
        + cavity[first_cavity..]
            .iter()
            .position(|c| !*c)
            .expect("the cavity closes");
    let (exact_open, exact_close) = (exact.tau_i / dt, exact.tau_c / dt);
    let lo = (closure.min(exact_close.ceil() as usize)).saturating_sub(1);
    let hi = closure.max(exact_close.ceil() as usize) + 1;
    let mut pressure = (0.0f64, (0.0, 0.0));
    for (step, &(e, x)) in p_err.iter().enumerate() {
        if !(lo..=hi).contains(&step) && e > pressure.0 {
            pressure = (e, (x, step as f64 * dt));
        }
    }
    Errors {
        front,
        front_at,
        front_reformation,
        life: (
            first_cavity as f64 - exact_open,
            closure as f64 - exact_close,
        ),
        pressure: pressure.0 / peak_exact,
        pressure_at: pressure.1,
        peak: (peak_num - peak_exact).abs() / peak_exact,
        volume,
        iterations,
    }
}

fn check<C: CavitationModel<f64> + Copy>(model: C) {
    let (nt, steps) = (400, 400);
    let exact = Exact::new();
    let e = run(model, &exact, nt, steps);
    eprintln!(
        "{}: oscillating squeeze, {nt} nodes, {steps} steps/period; exact cavity τ {:.4}…{:.4} \
         (rupture phase to {:.4}); front error {:.2} Δx (at τ {:.3}), {:.2} Δx in the reformation \
         phase; cavity opens/closes {:+.2}/{:+.2} steps late; pressure error {:.2e} (at x {:.3}, τ {:.3}); peak error {:.2e}; volume error {:.2e}; \
         film iterations max {} total {}",
        C::NAME,
        exact.tau_i,
        exact.tau_c,
        exact.tau_p,
        e.front,
        e.front_at,
        e.front_reformation,
        e.life.0,
        e.life.1,
        e.pressure,
        e.pressure_at.0,
        e.pressure_at.1,
        e.peak,
        e.volume,
        e.iterations.0,
        e.iterations.1
    );
    assert!(e.front <= 6.0, "cavity boundary error {} Δx", e.front);
    assert!(
        e.front_reformation <= 1.5,
        "reformation boundary error {} Δx",
        e.front_reformation
    );
    assert!(
        e.life.0.abs() <= 2.0 && e.life.1.abs() <= 2.0,
        "cavity life {:?} steps",
        e.life
    );
    assert!(e.pressure <= 0.03, "pressure error {}", e.pressure);
    assert!(e.peak <= 0.02, "peak pressure error {}", e.peak);
    assert!(e.volume <= 0.005, "volume error {}", e.volume);
}

#[test]
fn complementarity_matches_oscillating_squeeze() {
    check(Complementarity::new());
}

#[test]
fn p_theta_matches_oscillating_squeeze() {
    check(PTheta::default());
}
