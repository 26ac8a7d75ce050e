//! The kernel's steady entry points on arbitrary bearings: construction
//! (grid, geometry, profile, supplies, settings, both formulations, the
//! three asperity models), then a prescribed-position or prescribed-load
//! solve, rigid or elastic. Bad input must be a typed error; a solution
//! must be finite in every field and meet its tolerance.
#![no_main]

use arbitrary::{Result, Unstructured};
use bigend_fuzz::{
    BearingData, BearingJob, ElasticData, assert_converged, assert_finite_fields,
    assert_finite_report, assert_finite_solution, num, with_bearing,
};
use bigend_kernel::bearing::{Bearing, OperatingPoint};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::models::{AsperityModel, CavitationModel};
use bigend_kernel::workspace::Workspace;
use libfuzzer_sys::fuzz_target;

struct Steady {
    settings: SolverSettings<f64>,
}

impl BearingJob for Steady {
    fn run<C: CavitationModel<f64>, A: AsperityModel<f64>>(
        self,
        u: &mut Unstructured<'_>,
        b: &Bearing<f64, C, A>,
    ) -> Result<()> {
        let n = b.grid().len();
        let omega = num(u, 314.0)?;
        let op = if u.ratio(1u8, 8)? {
            OperatingPoint {
                journal_speed: omega,
                reference_speed: num(u, 314.0)?,
            }
        } else {
            OperatingPoint::steady(omega)
        };
        let data = ElasticData::arbitrary(u, n)?;
        let elastic = data.elastic();
        let mut ws = Workspace::with_memory(n, b.memory_with(&elastic));
        let (mut state, mut memory) = ws.split();
        let c = b.clearance();
        let result = if u.arbitrary()? {
            let e = [num(u, 0.5 * c)?, num(u, 0.1 * c)?];
            b.solve_position_with(&op, e, &elastic, &mut state, &mut memory)
        } else {
            let load = [num(u, 2000.0)?, num(u, 500.0)?];
            let start = [num(u, 0.3 * c)?, num(u, 0.3 * c)?];
            b.solve_load_with(&op, load, start, &elastic, &mut state, &mut memory)
        };
        if let Ok(eq) = result {
            assert_finite_solution(&eq.solution);
            assert_finite_report(&eq.balance);
            assert_converged(&eq.solution, &self.settings);
            assert_finite_fields(&[
                state.pressure,
                state.void_fraction,
                state.gap,
                state.asperity_pressure,
                state.deflection,
            ]);
        }
        Ok(())
    }
}

fn run(u: &mut Unstructured<'_>) -> Result<()> {
    let data = BearingData::arbitrary(u)?;
    with_bearing(
        u,
        &data,
        Steady {
            settings: data.settings,
        },
    )
}

fuzz_target!(|bytes: &[u8]| {
    let _ = run(&mut Unstructured::new(bytes));
});
