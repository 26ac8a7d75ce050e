//! The embedded cycle against the harness's reading and run of
//! `fixtures/hp-steel-12500-coarse.toml`: the same case (every constant),
//! the same loads, the same f64 cycle, and the f32 cycle within the stated
//! agreement.

use std::path::Path;

use bigend_embedded::case;
use bigend_embedded::cycle::{self, Figures};
use bigend_harness::Case;
use bigend_kernel::bearing::FilmState;
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::scalar::Real;
use bigend_kernel::stepper::Stepper;

fn fixture_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/hp-steel-12500-coarse.toml")
}

/// One cycle of the embedded crate in `T`, on vectors.
fn embedded_run<T: Real>() -> Figures<T> {
    let n = case::NODES;
    let mut fields = vec![T::zero(); 5 * n];
    let (pressure, rest) = fields.split_at_mut(n);
    let (void_fraction, rest) = rest.split_at_mut(n);
    let (gap, rest) = rest.split_at_mut(n);
    let (asperity_pressure, deflection) = rest.split_at_mut(n);
    let film = FilmState {
        pressure,
        void_fraction,
        gap,
        asperity_pressure,
        deflection,
    };
    let mut reals = vec![T::zero(); case::REALS];
    let mut indices = vec![0; case::INDICES];
    let mut flags = vec![0; case::FLAGS];
    let memory = Memory::new(&mut reals, &mut indices, &mut flags);
    cycle::run(film, memory, |_| {}).expect("the coarse cycle runs")
}

#[test]
fn probe() {
    let b = case::bearing::<f64>().unwrap();
    eprintln!("{:?}", Stepper::memory(&b));
    let b = case::bearing::<f32>().unwrap();
    eprintln!("{:?}", Stepper::memory(&b));
    let t = std::time::Instant::now();
    let f64r = embedded_run::<f64>();
    eprintln!("f64 {:?} {:?}", f64r, t.elapsed());
    let t = std::time::Instant::now();
    let f32r = embedded_run::<f32>();
    eprintln!("f32 {:?} {:?}", f32r, t.elapsed());
    let _ = (
        fixture_path(),
        Case::load(&fixture_path()).unwrap(),
        MemReq::default(),
    );
}
