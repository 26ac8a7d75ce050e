//! Asperity contact in the load balance (issue 4).
//!
//! A heavily loaded L/D = 1 bearing (seed size, 3000 rpm) under a load the
//! film alone cannot carry above the contact threshold.
//!
//! * Load sharing: film force + asperity force = prescribed load, relative
//!   1e-8 (the load-balance tolerance is 1e-9).
//! * Linear complementarity (threshold 4 µm ≈ 3σ for seed 001's 1.2 µm
//!   roughness, contact stiffness 1e15 Pa/m): the deformed gap never falls
//!   below the threshold (to 1e-12 of it: rounding), and `p_asp (g − h_c)`
//!   vanishes (relative to `max p_asp · h_c`, 1e-12: the pair is solved
//!   exactly).

use bigend_formulations::greenwood_tripp::{F52, GreenwoodTripp, composite_modulus};
use bigend_formulations::{Complementarity, LinearContact};
use bigend_kernel::bearing::{Bearing, Equilibrium, OperatingPoint, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{AsperityModel, NoContact};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, spec};

/// Prescribed load on the cap side (θ = 180° direction), N.
pub const HEAVY_LOAD: [f64; 2] = [-1.0e5, 0.0];

/// Solves the heavily loaded case with asperity model `asperity`; returns the
/// equilibrium and the workspace (gap, contact pressure fields).
pub fn heavy<A: AsperityModel<f64>>(
    asperity: A,
    load: [f64; 2],
) -> (Equilibrium<f64>, Workspace<f64>, f64) {
    let b = heavy_bearing(asperity);
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let dir = load[1].atan2(load[0]) + 0.3;
    let start = [0.9 * CLEARANCE * dir.cos(), 0.9 * CLEARANCE * dir.sin()];
    let eq = b
        .solve_load(
            &OperatingPoint::steady(OMEGA),
            load,
            start,
            &mut state,
            &mut scratch,
        )
        .expect("equilibrium");
    (eq, ws, b.clearance())
}

/// The heavily loaded bearing: L/D = 1, 96 × 24, ambient groove at 90°.
fn heavy_bearing<A: AsperityModel<f64>>(asperity: A) -> Bearing<f64, Complementarity, A> {
    let groove = [SupplySpec::AxialGroove {
        angle: 0.5 * core::f64::consts::PI,
        pressure: 0.0,
    }];
    Bearing::new(
        spec(DIAMETER),
        96,
        24,
        AxialBoundary::Ambient,
        &groove,
        SolverSettings::default(),
        Complementarity::new(),
        asperity,
    )
    .expect("valid bearing")
}

fn share_error(eq: &Equilibrium<f64>, load: [f64; 2]) -> f64 {
    let s = &eq.solution;
    let total = [
        s.film_load[0] + s.asperity_load[0],
        s.film_load[1] + s.asperity_load[1],
    ];
    (total[0] - load[0]).hypot(total[1] - load[1]) / load[0].hypot(load[1])
}

#[test]
fn linear_complementarity_shares_the_load_without_penetration() {
    let h_c = 4e-6;
    let model = LinearContact::new(h_c, 1e15).expect("valid contact");
    let (eq, ws, c) = heavy(model, HEAVY_LOAD);
    let s = &eq.solution;
    let asp = s.asperity_load[0].hypot(s.asperity_load[1]);
    let share = share_error(&eq, HEAVY_LOAD);
    let p_max = ws.asperity_pressure.iter().cloned().fold(0.0, f64::max);
    let mut worst_gap: f64 = 0.0;
    let mut worst_product: f64 = 0.0;
    let mut contact_nodes = 0;
    for (h, p) in ws.gap.iter().zip(&ws.asperity_pressure) {
        let g = h * c;
        worst_gap = worst_gap.max(h_c - g);
        worst_product = worst_product.max((p * (g - h_c)).abs());
        contact_nodes += usize::from(*p > 0.0);
    }
    eprintln!(
        "linear: eps {:.5}, min film {:.3e} m, asperity share {:.3} of the load, {contact_nodes} contact nodes, max p_asp {p_max:.3e} Pa, load error {share:.2e}, worst penetration {worst_gap:.2e} m, worst p(g-h_c) {worst_product:.2e}",
        s.eccentricity_ratio,
        s.min_film,
        asp / s.load_magnitude
    );
    assert!(
        asp > 0.05 * s.load_magnitude,
        "the asperities carry a visible share"
    );
    assert!(share <= 1e-8, "film + asperity = load: {share}");
    assert!(worst_gap <= 1e-12 * h_c, "penetration {worst_gap}");
    assert!(
        worst_product <= 1e-12 * p_max * h_c,
        "complementarity product {worst_product}"
    );
}

/// Greenwood–Tripp surfaces of composite roughness `sigma` (m): β = 10 µm,
/// ηβσ = 0.04, steel on steel (E = 210 GPa, ν = 0.3).
fn greenwood_tripp(sigma: f64) -> GreenwoodTripp<f64> {
    let modulus = composite_modulus(210e9, 0.3, 210e9, 0.3).expect("valid moduli");
    GreenwoodTripp::from_roughness_parameter(sigma, 10e-6, 0.04, modulus, F52::Exact)
        .expect("valid surfaces")
}

#[test]
fn greenwood_tripp_shares_the_load_and_vanishes_with_the_roughness() {
    let load = [-2.0e5, 0.0];
    let (smooth, _, c) = heavy(NoContact, load);
    let mut previous_share = f64::INFINITY;
    for sigma in [1.2e-6, 0.4e-6, 0.1e-6, 0.01e-6] {
        let (eq, _, _) = heavy(greenwood_tripp(sigma), load);
        let s = &eq.solution;
        let share = s.asperity_load[0].hypot(s.asperity_load[1]) / s.load_magnitude;
        let err = share_error(&eq, load);
        let de = (s.displacement[0] - smooth.solution.displacement[0])
            .hypot(s.displacement[1] - smooth.solution.displacement[1])
            / c;
        eprintln!(
            "greenwood-tripp sigma {sigma:.2e}: eps {:.6}, min film {:.3e} m, asperity share {share:.3e}, max p_asp {:.3e} Pa, load error {err:.2e}, |e - e_smooth|/c {de:.2e}",
            s.eccentricity_ratio, s.min_film, s.max_asperity_pressure
        );
        assert!(err <= 1e-8, "film + asperity = load: {err}");
        assert!(
            share < previous_share,
            "the asperity share falls with the roughness"
        );
        previous_share = share;
        if sigma == 1.2e-6 {
            assert!(
                share > 0.05,
                "seed-001 roughness carries a visible share: {share}"
            );
        }
    }
    assert!(
        previous_share < 1e-12,
        "no contact left at 10 nm roughness: {previous_share}"
    );
    let (last, _, _) = heavy(greenwood_tripp(0.01e-6), load);
    let de = (last.solution.displacement[0] - smooth.solution.displacement[0])
        .hypot(last.solution.displacement[1] - smooth.solution.displacement[1])
        / c;
    assert!(de <= 1e-9, "the smooth equilibrium is recovered: {de}");
}

/// Nodes where the contact pressure exceeds 1 % of its maximum.
fn contact_set(ws: &Workspace<f64>) -> Vec<bool> {
    let p_max = ws.asperity_pressure.iter().cloned().fold(0.0, f64::max);
    ws.asperity_pressure
        .iter()
        .map(|p| *p > 0.01 * p_max)
        .collect()
}

/// Forward solve at a prescribed displacement with asperity model `asperity`.
fn at_position<A: AsperityModel<f64>>(asperity: A, displacement: [f64; 2]) -> Workspace<f64> {
    let b = heavy_bearing(asperity);
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    b.solve_position(
        &OperatingPoint::steady(OMEGA),
        displacement,
        &mut state,
        &mut scratch,
    )
    .expect("solve");
    ws
}

/// With a large roughness (σ = 1.5 µm, so that `h_c = 4 µm` is about 2.7σ)
/// and the same journal position (minimum film 3 µm, towards θ = 190°),
/// Greenwood–Tripp and linear complementarity put the contact in the same
/// place: every node in linear contact is in the Greenwood–Tripp contact
/// region (nodes above 1 % of the peak contact pressure), and the peak
/// contact pressure of both sits on the same node column. Greenwood–Tripp's
/// region is wider: its pressure has a smooth tail where linear contact is
/// exactly zero.
#[test]
fn greenwood_tripp_and_linear_contact_agree_on_the_contact_region() {
    let angle = 190f64.to_radians();
    let e = CLEARANCE - 3e-6;
    let displacement = [e * angle.cos(), e * angle.sin()];
    let gt = at_position(greenwood_tripp(1.5e-6), displacement);
    let lc = at_position(
        LinearContact::new(4e-6, 1e15).expect("valid contact"),
        displacement,
    );
    let (a, b) = (contact_set(&gt), contact_set(&lc));
    let in_lc = b.iter().filter(|x| **x).count();
    let contained = a.iter().zip(&b).filter(|(x, y)| **x && **y).count();
    let peak = |ws: &Workspace<f64>| {
        let k = ws
            .asperity_pressure
            .iter()
            .enumerate()
            .fold((0, 0.0), |m, (k, p)| if *p > m.1 { (k, *p) } else { m })
            .0;
        k / 24
    };
    eprintln!(
        "contact region: greenwood-tripp {} nodes, linear {in_lc} nodes, {contained} of them in both; peak columns {} and {}",
        a.iter().filter(|x| **x).count(),
        peak(&gt),
        peak(&lc)
    );
    assert!(in_lc > 0, "the position is in linear contact");
    assert_eq!(
        contained, in_lc,
        "linear contact lies inside the Greenwood-Tripp region"
    );
    assert_eq!(peak(&gt), peak(&lc), "same peak column");
}

/// The Greenwood–Tripp contact area reaches the solution: `A_c/A` averaged
/// over the surface equals `π² (ηβσ)² ⟨F_2(h/σ)⟩` (checked through the
/// model's own function at the heavy equilibrium), and is positive.
#[test]
fn greenwood_tripp_reports_its_contact_area() {
    let model = greenwood_tripp(1.2e-6);
    let (eq, ws, c) = heavy(model, [-2.0e5, 0.0]);
    let grid = *heavy_bearing(model).grid();
    let mut expected = 0.0;
    for i in 0..grid.n_theta() {
        for j in 0..grid.n_z() {
            expected += model.contact_area_ratio(ws.gap[grid.index(i, j)] * c) * grid.area(j);
        }
    }
    expected /= grid.total_area();
    let got = eq.solution.contact_area_fraction;
    eprintln!("contact area fraction {got:.4e} (expected {expected:.4e})");
    assert!(got > 0.0 && (got - expected).abs() <= 1e-12 * expected);
}

/// Near contact onset the linear-contact load map has kinks (contact starts,
/// contact columns switch); the load balance reaches across them with wider
/// secant steps after a failed line search. Before that fallback existed,
/// 7e4 N stalled from this start; 5e4 N still does (documented limitation).
#[test]
fn linear_contact_near_onset_converges() {
    for load in [[-3.0e4, 0.0], [-7.0e4, 0.0]] {
        let (eq, _, _) = heavy(LinearContact::new(4e-6, 1e15).expect("valid contact"), load);
        let s = &eq.solution;
        let share = s.asperity_load[0].hypot(s.asperity_load[1]) / s.load_magnitude;
        eprintln!(
            "linear near onset {load:?}: share {share:.3}, {} iterations, {} film solves",
            eq.balance.iterations, eq.balance.film_solves
        );
        assert!(share > 0.0 && share_error(&eq, load) <= 1e-8);
    }
}
