//! The coarse real-time engine cycle of bigend, without an allocator.
//!
//! One crate that the firmware (`firmware/`, a Cortex-M4F on QEMU's
//! `mps2-an386` board) and the host (its tests, the `coarse_cycle` bench)
//! both call, so the emulated and the host runs solve the same case with the
//! same code, only the scalar type and the machine differ:
//!
//! - [`case`]: the case of `fixtures/hp-steel-12500-coarse.toml` as
//!   constants (the firmware has no file system and no TOML parser), the
//!   cylinder-pressure curve as a table generated from the fixture's CSV by
//!   the build script, and the kernel objects built from them. The tests
//!   check every constant against the harness's reading of the fixture.
//! - [`cycle`]: one engine cycle on caller buffers ([`cycle::Buffers`]): film, linear contact and
//!   load balance of every 2° step ([`bigend_kernel::stepper::Stepper`]),
//!   a failed step retried as two half steps as the harness does, and the
//!   figures of the cycle (MOFT, POFP and where they occur).
//! - [`agreement`]: when two runs (host f64, host f32, target) agree.
//!
//! Memory is the caller's: [`case::NODES`] values per film field and the
//! [`case::REALS`] scalars, [`case::INDICES`] indices and [`case::FLAGS`]
//! flags of [`bigend_kernel::memory::Memory`]; on a microcontroller these
//! are `static` arrays, on the host a `Box` ([`cycle::Buffers`] holds them).
//!
//! Decisions (`docs/embedded.md` has the measurements):
//!
//! - **Linear complementarity contact, not Greenwood–Tripp.** A rigid
//!   journal with Greenwood–Tripp contact sinks onto the bore near
//!   gas-exchange TDC on this case (the load balance fails at 46° crank in
//!   the first cycle, ε = 0.998): its pressure is finite at `h = 0`. The
//!   linear contact of the full fixture deforms and keeps the film open.
//! - **Complementarity on the dense block-cyclic LU**, not p-θ: the Newton
//!   system has a Jacobian, so the load balance is one bordered Newton
//!   iteration per step (monolithic), where p-θ needs an outer iteration of
//!   whole film solves with a finite-difference Jacobian; the block-cyclic
//!   LU needs no allocation, and on 48 × 8 nodes its `O(Nθ Nz³)` work is
//!   small. Both formulations are generic over the scalar, but p-θ fails
//!   this case already in f64 (load balance at 360° crank, after 300 times
//!   complementarity's time for half the cycle; `docs/embedded.md`).
//! - **f32 tolerances** `solver.tolerance = 1e-4` (scaled mass and
//!   complementarity residual) and `solver.load_tolerance = 1e-4`: f32 has
//!   a unit roundoff of 6e-8, and the mass residual of a node sums face
//!   fluxes several hundred times larger than itself near the peak
//!   pressure, so the f32 Newton stalls at a residual of 3.9e-5 on the
//!   hardest steps (measured: at `1e-5` the cycle fails at 186°), `1e-4`
//!   leaves a factor 2.5. The f64 default `1e-10` is out of the question.
//!   The fixture sets them, so the host f64 run of `bigend run` solves to
//!   the same tolerances; [`agreement`] says how close the runs must be.

#![no_std]
#![deny(missing_docs)]

pub mod agreement;
pub mod case;
pub mod cycle;
