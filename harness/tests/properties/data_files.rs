//! The data files a run reads after validation (bore shape, FE compliance
//! and nodes, inertia loads, fretting history) with one line broken: the
//! run fails before solving with one error line naming the case file, the
//! key that names the data file, the data file and its line.

use bigend_harness::case::Case;
use bigend_harness::run::{Outputs, run_case};
use proptest::prelude::*;

use crate::cases::{CaseFiles, any_case};
use crate::{one_line, scratch};

/// Each data file and the case key that names it.
const FILES: &[(&str, &str)] = &[
    ("bore.csv", "bearing.profile.shape"),
    ("nodes.csv", "elastic.nodes"),
    ("c.mtx", "elastic.matrix"),
    ("inertia.csv", "elastic.inertia_loads"),
    ("fretting.csv", "damage.fretting_history"),
];

/// Runs `c` from disk; the error line of a failing run.
fn run_error(c: &CaseFiles) -> Result<String, TestCaseError> {
    let dir = scratch("data-files");
    let path = c.write(&dir);
    let case = Case::load(&path).map_err(|e| TestCaseError::fail(one_line(&e)))?;
    let outputs = Outputs {
        plots: false,
        vtk: false,
    };
    let result = run_case(&case, &path, &dir.join("out"), outputs, "");
    let _ = std::fs::remove_dir_all(&dir);
    match result {
        Ok(_) => Err(TestCaseError::fail(format!("ran:\n{}", c.toml()))),
        Err(e) => Ok(one_line(&e)),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn a_malformed_data_file_line_is_named(
        c in any_case(),
        pick in any::<prop::sample::Index>(),
        row in any::<prop::sample::Index>(),
        comments in 0usize..3,
    ) {
        let present: Vec<(&str, &str)> = FILES
            .iter()
            .copied()
            .filter(|(name, _)| c.files.iter().any(|(n, _)| n == name))
            .collect();
        prop_assume!(!present.is_empty());
        let (name, key) = *pick.get(&present);
        let mut bad = c.clone();
        let text = bad.file_mut(name);
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        // The first data line: after the CSV header, or after the Matrix
        // Market banner and size line.
        let first = if name.ends_with(".mtx") { 2 } else { 1 };
        // Comment lines (and, in a CSV, a blank line) before the data
        // shift the line numbers.
        let (comment, blank) = if name.ends_with(".mtx") { ("% note", false) } else { ("# note", true) };
        for _ in 0..comments {
            lines.insert(first, comment.into());
            if blank {
                lines.insert(first, String::new());
            }
        }
        let shift = comments * if blank { 2 } else { 1 };
        let data = lines.len() - first - shift;
        let at = first + shift + row.index(data);
        let separator = if name.ends_with(".mtx") { ' ' } else { ',' };
        let mut fields: Vec<&str> = lines[at].split(separator).collect();
        let last = fields.len() - 1;
        fields[last] = "1.5.5";
        lines[at] = fields.join(&separator.to_string());
        *text = lines.join("\n") + "\n";
        let line = run_error(&bad)?;
        let file = format!("{name} line {}:", at + 1);
        prop_assert!(!line.contains('\n'), "{line:?}");
        prop_assert!(line.contains(&format!("case.toml: {key}: ")), "{line}");
        prop_assert!(line.contains(&file), "{line} does not name {file}");
    }
}
