//! `bigend verify` (issue 11): passes on the shipped references (steady,
//! cycle and grid-convergence checks) and writes its report and plots; a
//! copy of the folder with a steady reference and a cycle reference
//! perturbed by 10 % (beyond their 3 % tolerance) and the expected observed
//! order halved (beyond its 25 %) fails with a non-zero exit and exactly
//! those rows marked **FAIL**; a bad `convergence.csv` is refused naming its
//! line.

use std::path::Path;

use super::{TempDir, bigend, fixture};

/// Copies `fixtures/verification` into a temp folder, replacing in the file
/// `name` each `from` (which must occur) by its `to`.
fn copy_with(label: &str, name: &str, edits: &[(&str, &str)]) -> TempDir {
    let copy = TempDir::new(label);
    for entry in std::fs::read_dir(fixture("verification")).unwrap() {
        let path = entry.unwrap().path();
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let mut text = std::fs::read_to_string(&path).unwrap();
        if file == name {
            for (from, to) in edits {
                assert!(text.contains(from), "{from} in {name}");
                text = text.replace(from, to);
            }
        }
        copy.write(&file, &text);
    }
    copy
}

/// Decodes the PNG `path` and returns its size.
fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    ));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    (info.width, info.height)
}

#[test]
fn shipped_references_pass_and_a_perturbed_one_fails() {
    let out = TempDir::new("verify");
    let dir = fixture("verification").display().to_string();
    let out_dir = out.path().join("ok").display().to_string();
    let ok = bigend(&["verify", &dir, "--out", &out_dir], None);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let report = std::fs::read_to_string(out.path().join("ok/verification.md")).unwrap();
    assert!(report.contains("19 of 19 checks pass."), "{report}");
    for row in [
        "| squeeze-ld0125 | max_eccentricity_ratio |",
        "| squeeze-ld0125 | min_film_m |",
        "| rb-ld1-cycle | max_eccentricity_ratio |",
        "| rb-ld1-cycle | min_film_m |",
        "| rb-ld1-eps06 | observed order of load_n |",
    ] {
        assert!(report.contains(row), "{row}\n{report}");
    }
    // The study's table: one row per grid, coarse to fine.
    assert!(report.contains("## Grid convergence: rb-ld1-eps06, load_n"));
    for grid in ["| 24 x 6 |", "| 48 x 12 |", "| 96 x 24 |", "| 192 x 48 |"] {
        assert!(report.contains(grid), "{grid}\n{report}");
    }
    for (stem, size) in [
        ("verify_rb-ld1_sommerfeld", (900, 560)),
        ("verify_squeeze-ld0125_eccentricity_ratio", (1000, 800)),
        ("verify_convergence_rb-ld1-eps06_load_n", (900, 560)),
    ] {
        let plots = out.path().join("ok/plots");
        assert_eq!(png_size(&plots.join(format!("{stem}.png"))), size, "{stem}");
        assert!(plots.join(format!("{stem}.svg")).exists(), "{stem}.svg");
    }
    // A steady row, a cycle row and the study's expected order perturbed.
    let refs = copy_with(
        "verify-bad",
        "references.csv",
        &[
            (
                "rb-ld1-eps06,sommerfeld,0.121,",
                "rb-ld1-eps06,sommerfeld,0.1331,",
            ),
            (
                "squeeze-ld0125,min_film_m,1.99853193e-5,",
                "squeeze-ld0125,min_film_m,2.19838512e-5,",
            ),
        ],
    );
    let conv = refs.path().join("convergence.csv");
    let text = std::fs::read_to_string(&conv).unwrap();
    assert!(text.contains(",24x6,4,2,2.0,0.25,"));
    std::fs::write(
        &conv,
        text.replace(",24x6,4,2,2.0,0.25,", ",24x6,4,2,1.0,0.25,"),
    )
    .unwrap();
    let bad_dir = refs.path().display().to_string();
    let bad_out = out.path().join("bad").display().to_string();
    let bad = bigend(&["verify", &bad_dir, "--out", &bad_out], None);
    assert!(!bad.status.success(), "a failing check exits non-zero");
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("3 of 19 verification checks failed"),
        "{stderr}"
    );
    let report = std::fs::read_to_string(out.path().join("bad/verification.md")).unwrap();
    for start in [
        "| rb-ld1-eps06 | sommerfeld |",
        "| squeeze-ld0125 | min_film_m |",
        "| rb-ld1-eps06 | observed order of load_n |",
    ] {
        let row = report.lines().find(|l| l.starts_with(start)).unwrap();
        assert!(row.ends_with("| **FAIL** |"), "{row}");
    }
    assert_eq!(report.matches("**FAIL** |").count(), 3, "{report}");
}

#[test]
fn a_bad_convergence_study_is_refused_naming_its_line() {
    let copy = copy_with(
        "verify-bad-study",
        "convergence.csv",
        &[("rb-ld1-eps06,load_n,", "rb-ld1-eps06,load,")],
    );
    let out = copy.path().join("out").display().to_string();
    let o = bigend(
        &["verify", &copy.path().display().to_string(), "--out", &out],
        None,
    );
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("convergence.csv: line 8: quantity `load` is not a refinement quantity"),
        "{stderr}"
    );
}
