//! Shared bearing set-up for the verification tests.

use bigend_kernel::bearing::{Bearing, BearingSpec, OperatingPoint, SteadySolution, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::gap::{BoreProfile, Clearance};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{AsperityModel, CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;

/// Journal bearing of seed size: D = 50 mm, c = 50 µm, μ = 0.01 Pa s.
pub const DIAMETER: f64 = 0.05;
/// Radial clearance, m.
pub const CLEARANCE: f64 = 50e-6;
/// Viscosity, Pa s.
pub const VISCOSITY: f64 = 0.01;
/// Journal speed, rad/s (3000 rpm).
pub const OMEGA: f64 = 3000.0 * core::f64::consts::PI / 30.0;

/// The seed-size bearing data with length `length` (m).
pub fn spec(length: f64) -> BearingSpec<f64> {
    BearingSpec {
        diameter: DIAMETER,
        length,
        clearance: Clearance::fixed(CLEARANCE),
        profile: BoreProfile::default(),
        viscosity: VISCOSITY,
        ambient_pressure: 0.0,
    }
}

/// A smooth bearing of length `length` on an `nt × nz` grid with the given supplies.
pub fn bearing<C: CavitationModel<f64>>(
    model: C,
    length: f64,
    nt: usize,
    nz: usize,
    axial: AxialBoundary,
    supplies: &[SupplySpec<f64>],
) -> Bearing<f64, C> {
    Bearing::new(
        spec(length),
        nt,
        nz,
        axial,
        supplies,
        SolverSettings::default(),
        model,
        NoContact,
    )
    .expect("valid bearing")
}

/// Steady solve at eccentricity `eps` with the displacement along θ = 0 and a
/// flooded ambient groove at the maximum gap (θ = 180°).
pub fn grooved_at_max_gap<C: CavitationModel<f64>>(
    model: C,
    length: f64,
    nt: usize,
    nz: usize,
    eps: f64,
) -> SteadySolution<f64> {
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    solve_at(
        &bearing(model, length, nt, nz, AxialBoundary::Ambient, &groove),
        eps,
    )
}

/// Steady solve of `b` at 3000 rpm, eccentricity `eps` along θ = 0, from a cold start.
pub fn solve_at<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    b: &Bearing<f64, C, A>,
    eps: f64,
) -> SteadySolution<f64> {
    let mut ws = Workspace::new(b);
    let (mut state, mut scratch) = ws.split();
    b.solve_position(
        &OperatingPoint::steady(OMEGA),
        [eps * CLEARANCE, 0.0],
        &mut state,
        &mut scratch,
    )
    .expect("steady solve converges")
}

/// The film of the default bearing (L/D = 1, groove at the largest gap,
/// ε = 0.6, cold start) on `nt × nz` under `model`: pressure, void fraction
/// and the film solve's report.
pub fn default_film<C: CavitationModel<f64>>(
    model: C,
    nt: usize,
    nz: usize,
) -> (Vec<f64>, Vec<f64>, bigend_kernel::film::FilmReport<f64>) {
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    let b = bearing(model, DIAMETER, nt, nz, AxialBoundary::Ambient, &groove);
    let mut ws = Workspace::new(&b);
    let (mut state, mut scratch) = ws.split();
    let s = b
        .solve_position(
            &OperatingPoint::steady(OMEGA),
            [0.6 * CLEARANCE, 0.0],
            &mut state,
            &mut scratch,
        )
        .expect("steady solve converges");
    (ws.pressure.to_vec(), ws.void_fraction.to_vec(), s.film)
}

/// Relative difference `|a − b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Reads `fixtures/reference/<name>`, skipping `#` comment lines and the header.
pub fn reference_rows(name: &str) -> Vec<Vec<f64>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/reference/");
    let text = std::fs::read_to_string(format!("{path}{name}")).expect("reference file");
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse().expect("number"))
                .collect()
        })
        .collect()
}
