//! The case parser and validator on arbitrary text: the TOML case file up
//! to the first NUL byte, and after it the CSV every data file the
//! validation reads resolves to (the cylinder-pressure curve or the load
//! diagram of a cycle case). An invalid case must be one error line naming
//! the key (or the TOML line); a valid cycle case must give a finite load,
//! relative speed and crankpin-hole angle over the cycle.
#![no_main]

use std::io;
use std::path::Path;

use bigend_harness::case::{Case, DataFiles};
use libfuzzer_sys::fuzz_target;

/// Every data file has the same text.
struct AnyFile<'a>(&'a str);

impl DataFiles for AnyFile<'_> {
    fn read(&self, _file: &Path) -> io::Result<String> {
        Ok(self.0.to_owned())
    }
}

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = core::str::from_utf8(bytes) else {
        return;
    };
    let (toml, csv) = text.split_once('\0').unwrap_or((text, ""));
    match Case::from_toml_with(toml, Path::new("dir"), &[], &AnyFile(csv)) {
        Ok(case) => {
            if let Some(cycle) = &case.cycle {
                for crank in [0.0, 0.5, 180.0, 359.9, 360.0, 719.99, 1e4] {
                    let (w, omega_rel) = cycle.load_at(crank);
                    assert!(
                        w.iter().all(|x| x.is_finite()) && omega_rel.is_finite(),
                        "load {w:?}, ω_rel {omega_rel} at {crank}° of a valid case"
                    );
                    if let Some(a) = cycle.crankpin_hole_angle(1.0, crank) {
                        assert!(a.is_finite(), "hole angle {a} at {crank}°");
                    }
                }
            }
        }
        Err(issue) => {
            let line = issue.to_string();
            assert!(!issue.key.is_empty(), "no key: {line:?}");
            assert!(
                !line.contains('\n') && !line.contains('\r'),
                "not one line: {line:?}"
            );
        }
    }
});
