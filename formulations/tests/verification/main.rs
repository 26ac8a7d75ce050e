//! Verification of the cavitation formulations against closed forms and
//! published tables (`fixtures/reference/`, copied from `shared/reference/`).
//!
//! Every check is written once, generic over the cavitation model, and
//! instantiated per formulation at the bottom of each module.

mod agreement;
mod average_flow;
mod common;
mod compliant_long_bearing;
mod contact;
mod cycle;
mod damage;
mod elastic;
mod friction;
mod inverse;
mod linear_solvers;
mod mass_balance;
mod nested;
mod no_alloc;
mod ocvirk;
mod oscillating_squeeze;
mod pair_functions;
mod raimondi_boyd;
mod single_precision;
mod snapshots;
#[cfg(feature = "sparse")]
mod sparse;
mod squeeze;
