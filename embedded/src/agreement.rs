//! When two runs of the coarse cycle agree: the rule the host tests, the
//! firmware check (`examples/check_firmware.rs`) and `.ci/run` apply.
//!
//! The compared figures are MOFT and POFP with their crank angles, and,
//! because the MOFT of this case sits on the contact threshold `h_c` (the
//! film gap of the linear contact never falls below it), the two figures
//! that show how deep the contact goes: the largest eccentricity ratio and
//! the largest asperity pressure.
//!
//! **Values**, relative: every run stops its Newton iterations within the
//! fixture's tolerances, `1e-4` on the scaled mass residual and `1e-4` of
//! the load, anywhere inside that ball around the discrete solution, and
//! f32 itself leaves a residual floor of about `4e-5` (measured: the f32
//! Newton stalls at `3.9e-5` on its hardest steps). Two runs may thus
//! stop up to twice the tolerance apart, and a figure moves by that times
//! its sensitivity to the residual and the load; allowing a sensitivity up
//! to 5 (a peak pressure grows faster than the load near the wall) gives
//! `2 · 1e-4 · 5 = 1e-3` = [`F64_RELATIVE`]
//! against the host f64 run. The backward-differentiation history does not
//! amplify a step's error (each step's position is fixed by its own load
//! balance; BDF2 is stable), so the bound does not grow over the 360 steps.
//! Measured (`docs/embedded.md`): the tolerance itself moves the f64 POFP
//! by 2.6e-6 and the peak asperity pressure by 9.0e-6 (1e-4 against the
//! default 1e-10), f32 against f64 stays below 1e-5 on the host, 4e-5 on
//! the target: the bound holds with a margin of 25 or more.
//! Against the host f32 run, the same code in the same scalar type, the
//! only difference is the last bits of the transcendental functions (the
//! `libm` crate on the target, the system's on the host), which move where
//! the Newton stops within one tolerance: [`F32_RELATIVE`] = `1e-4`.
//!
//! **Crank angles** must be equal: the steps next to each figure's step are
//! at least 1.1 % away from it (the film before the first contact step is
//! 1.2 % above `h_c`; the runner-up of the peak asperity pressure is 1.1 %
//! below it, of the POFP 9 %), ten times the value tolerance.

use crate::cycle::Figures;

/// Relative agreement of a run with the host f64 run (module docs).
pub const F64_RELATIVE: f64 = 1e-3;
/// Relative agreement of two f32 runs, target and host (module docs).
pub const F32_RELATIVE: f64 = 1e-4;

/// The first figure in which two runs disagree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disagreement {
    /// Which figure.
    pub figure: &'static str,
    /// Its value in the run checked.
    pub value: f64,
    /// Its value in the reference run.
    pub reference: f64,
}

/// Figures by name.
type Named<const N: usize> = [(&'static str, f64); N];

/// The compared figures of `f`, by name: values, then crank angles.
fn named(f: &Figures<f64>) -> (Named<4>, Named<2>) {
    (
        [
            ("moft_m", f.moft),
            ("pofp_pa", f.pofp),
            ("max_eccentricity_ratio", f.max_eccentricity_ratio),
            ("max_asperity_pressure_pa", f.max_asperity_pressure),
        ],
        [
            ("moft_crank_deg", f.moft_crank_deg),
            ("pofp_crank_deg", f.pofp_crank_deg),
        ],
    )
}

/// Checks `run` against `reference`: each value within `relative` of the
/// reference's, each crank angle equal.
///
/// # Errors
/// The first [`Disagreement`].
pub fn check(
    run: &Figures<f64>,
    reference: &Figures<f64>,
    relative: f64,
) -> Result<(), Disagreement> {
    let ((values, angles), (ref_values, ref_angles)) = (named(run), named(reference));
    let off =
        |(figure, value): (&'static str, f64), (_, reference): (&'static str, f64)| Disagreement {
            figure,
            value,
            reference,
        };
    for (v, r) in values.into_iter().zip(ref_values) {
        // False for a NaN too.
        let within = (v.1 - r.1).abs() <= relative * r.1.abs();
        if !within {
            return Err(off(v, r));
        }
    }
    for (v, r) in angles.into_iter().zip(ref_angles) {
        if v.1 != r.1 {
            return Err(off(v, r));
        }
    }
    Ok(())
}
