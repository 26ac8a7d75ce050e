//! Criterion benches of bigend live in `benches/`; this library holds what
//! several of them share: the default bearing.

use bigend_kernel::bearing::{Bearing, BearingSpec, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::gap::{BoreProfile, Clearance};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{AsperityModel, CavitationModel};

/// Radial clearance of the bench bearing, m.
pub const CLEARANCE: f64 = 50e-6;

/// Journal speed, rad/s (3000 rpm).
pub const OMEGA: f64 = 3000.0 * core::f64::consts::PI / 30.0;

/// The default bearing (`fixtures/ld1-eps06.toml`: D = L = 50 mm,
/// c = 50 µm, μ = 0.01 Pa s, flooded groove at 180° at 0 Pa, ambient edges)
/// on an `nt × nz` grid with the given models and settings.
///
/// # Panics
/// For a grid the kernel refuses (the benches' grids are valid).
pub fn default_bearing<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    model: C,
    asperity: A,
    settings: SolverSettings<f64>,
    nt: usize,
    nz: usize,
) -> Bearing<f64, C, A> {
    let spec = BearingSpec {
        diameter: 0.05,
        length: 0.05,
        clearance: Clearance::fixed(CLEARANCE),
        profile: BoreProfile::default(),
        viscosity: 0.01,
        ambient_pressure: 0.0,
    };
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    Bearing::new(
        spec,
        nt,
        nz,
        AxialBoundary::Ambient,
        &groove,
        settings,
        model,
        asperity,
    )
    .expect("valid bench bearing")
}
