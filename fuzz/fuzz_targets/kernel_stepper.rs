//! The kernel's engine-cycle stepper on arbitrary bearings: stepper
//! construction, start, and a few steps (prescribed load or displacement,
//! arbitrary step lengths, speeds and moving supplies, either integrator,
//! rigid or elastic), each committed when it succeeds. Bad input must be a
//! typed error; a step's solution must be finite in every field and meet
//! its tolerance, and a failed step must leave the fields finite.
#![no_main]

use arbitrary::{Result, Unstructured};
use bigend_fuzz::{
    BearingData, BearingJob, ElasticData, assert_converged, assert_finite_fields,
    assert_finite_report, assert_finite_solution, num, with_bearing,
};
use bigend_kernel::bearing::{Bearing, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::models::{AsperityModel, CavitationModel};
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;
use libfuzzer_sys::fuzz_target;

struct Steps<'d> {
    settings: SolverSettings<f64>,
    supplies: &'d [SupplySpec<f64>],
}

/// `supplies` turned by `angle` (rad): a crankpin hole moving with the crank.
fn turned(supplies: &[SupplySpec<f64>], angle: f64) -> Vec<SupplySpec<f64>> {
    supplies
        .iter()
        .map(|s| match *s {
            SupplySpec::AxialGroove { angle: a, pressure } => SupplySpec::AxialGroove {
                angle: a + angle,
                pressure,
            },
            SupplySpec::Hole {
                angle: a,
                z,
                diameter,
                pressure,
            } => SupplySpec::Hole {
                angle: a + angle,
                z,
                diameter,
                pressure,
            },
        })
        .collect()
}

impl BearingJob for Steps<'_> {
    fn run<C: CavitationModel<f64>, A: AsperityModel<f64>>(
        self,
        u: &mut Unstructured<'_>,
        b: &Bearing<f64, C, A>,
    ) -> Result<()> {
        let n = b.grid().len();
        let data = ElasticData::arbitrary(u, n)?;
        let elastic = data.elastic();
        let mut ws = Workspace::with_memory(n, Stepper::memory_with(b, &elastic));
        let (film, memory) = ws.split();
        let integrator = if u.arbitrary()? {
            Integrator::Bdf2
        } else {
            Integrator::BackwardEuler
        };
        let omega = num(u, 1000.0)?;
        let Ok(mut stepper) = Stepper::new(b, integrator, omega, memory) else {
            return Ok(());
        };
        let c = b.clearance();
        let mut state = StepState {
            film,
            displacement: [num(u, 0.0)?, num(u, 0.0)?],
        };
        if u.ratio(1u8, 4)? {
            state.displacement = [num(u, 0.2 * c)?, num(u, 0.1 * c)?];
        }
        if stepper
            .start(b, self.supplies, &elastic, &mut state, &mut ())
            .is_err()
        {
            return Ok(());
        }
        for _ in 0..u.int_in_range(1u8..=4)? {
            let target = if u.ratio(3u8, 4)? {
                StepTarget::Load([num(u, 5000.0)?, num(u, 2000.0)?])
            } else {
                StepTarget::Displacement([num(u, 0.4 * c)?, num(u, 0.2 * c)?])
            };
            let supplies = turned(self.supplies, num(u, 0.1)?);
            let inputs = StepInputs {
                target,
                journal_speed: num(u, omega)?,
                dt: num(u, 2e-4)?,
                supplies: &supplies,
                elastic,
            };
            match stepper.step(b, &inputs, &mut state) {
                Ok(report) => {
                    assert_finite_solution(&report.solution);
                    assert_finite_report(&report.balance);
                    assert_converged(&report.solution, &self.settings);
                    if u.ratio(7u8, 8)? {
                        stepper.commit(b, &state, &mut ());
                    }
                }
                Err(_) => {}
            }
            let f = &state.film;
            assert_finite_fields(&[
                f.pressure,
                f.void_fraction,
                f.gap,
                f.asperity_pressure,
                f.deflection,
                &state.displacement,
            ]);
        }
        Ok(())
    }
}

fn run(u: &mut Unstructured<'_>) -> Result<()> {
    let data = BearingData::arbitrary(u)?;
    let job = Steps {
        settings: data.settings,
        supplies: &data.supplies,
    };
    with_bearing(u, &data, job)
}

fuzz_target!(|bytes: &[u8]| {
    let _ = run(&mut Unstructured::new(bytes));
});
