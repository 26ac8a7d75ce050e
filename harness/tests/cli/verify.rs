//! `bigend verify` (issue 11): passes on the shipped references; a copy of
//! the folder with one reference perturbed by 10 % (beyond its 3 %
//! tolerance) fails with a non-zero exit and that row marked **FAIL**.

use super::{TempDir, bigend, fixture};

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
    assert!(report.contains("14 of 14 checks pass."), "{report}");
    assert!(
        out.path()
            .join("ok/plots/verify_rb-ld1_sommerfeld.png")
            .exists()
    );
    // A copy with the ε = 0.6 Sommerfeld number off by 10 %.
    let copy = TempDir::new("verify-bad");
    for entry in std::fs::read_dir(fixture("verification")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let text = if name == "references.csv" {
            assert!(text.contains("rb-ld1-eps06,sommerfeld,0.121,"));
            text.replace(
                "rb-ld1-eps06,sommerfeld,0.121,",
                "rb-ld1-eps06,sommerfeld,0.1331,",
            )
        } else {
            text
        };
        copy.write(&name, &text);
    }
    let bad_dir = copy.path().display().to_string();
    let bad_out = out.path().join("bad").display().to_string();
    let bad = bigend(&["verify", &bad_dir, "--out", &bad_out], None);
    assert!(!bad.status.success(), "a failing check exits non-zero");
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("1 of 14 verification checks failed"),
        "{stderr}"
    );
    let report = std::fs::read_to_string(out.path().join("bad/verification.md")).unwrap();
    let row = report
        .lines()
        .find(|l| l.starts_with("| rb-ld1-eps06 | sommerfeld |"))
        .unwrap();
    assert!(row.ends_with("| **FAIL** |"), "{row}");
    assert_eq!(report.matches("**FAIL** |").count(), 1, "{report}");
}
