//! `[elastic]` and imported bore shapes through the `bigend` binary: a
//! steady run with each compliance source writes its deformation into
//! `summary.json`, and bad compliance inputs give one error line naming
//! the file and line, or the key.

use super::bad_input::check_error;
use super::{BASE, TempDir, bigend_to};

/// `BASE` (D = L = 50 mm, c = 50 µm, 3000 rpm, 2 kN) with `extra` appended.
fn case(extra: &str) -> String {
    format!("{BASE}\n{extra}")
}

/// A 4 × 3 node FE compliance over the whole bore (nodes at z = ±L/2 and
/// 0, θ every 90°) as a symmetric Matrix Market file:
/// `C = 2e-9 I + 0.5e-9 S` m/N with `S` the adjacency of the four nodes
/// around each ring (a 4-cycle, eigenvalues 2, 0, 0, −2: `C`'s are ≥ 1e-9,
/// positive definite).
const NODES: &str = "node,theta_deg,z_m\n\
1,0,-0.025\n2,90,-0.025\n3,180,-0.025\n4,270,-0.025\n\
5,0,0\n6,90,0\n7,180,0\n8,270,0\n\
9,0,0.025\n10,90,0.025\n11,180,0.025\n12,270,0.025\n";

fn matrix_market() -> String {
    let mut entries = Vec::new();
    for ring in 0..3 {
        for k in 0..4 {
            let i = 4 * ring + k + 1;
            let next = 4 * ring + (k + 1) % 4 + 1;
            entries.push(format!("{i} {i} 2e-9"));
            // Lower triangle of the symmetric storage.
            entries.push(format!("{} {} 0.5e-9", i.max(next), i.min(next)));
        }
    }
    format!(
        "%%MatrixMarket matrix coordinate real symmetric\n12 12 {}\n{}\n",
        entries.len(),
        entries.join("\n")
    )
}

/// Runs `text` (with `files` beside it) and returns `summary.json`.
fn summary(label: &str, text: &str, files: &[(&str, &str)]) -> serde_json::Value {
    let dir = TempDir::new(label);
    for (name, body) in files {
        dir.write(name, body);
    }
    let file = dir.write(&format!("{label}.toml"), text);
    let out_dir = dir.path().join("out");
    let out = bigend_to(&["run", &file.display().to_string()], &out_dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary");
    serde_json::from_str(&text).expect("json")
}

#[test]
fn each_compliance_source_deforms_and_reports() {
    let rigid = summary("el-rigid", &case(""), &[]);
    assert!(rigid.get("elastic").is_none());
    let p_rigid = rigid["max_pressure_pa"].as_f64().unwrap();
    let mm = matrix_market();
    let sources = [
        (
            "el-winkler",
            "[elastic]\nmodel = \"winkler\"\nliner_thickness = 1e-3\nliner_modulus = 2e9\n",
        ),
        (
            "el-ring",
            "[elastic]\nmodel = \"ring\"\nmodulus = 70e9\nring_thickness = 0.008\n",
        ),
        (
            "el-import",
            "[elastic]\nmodel = \"import\"\nmatrix = \"c.mtx\"\nnodes = \"nodes.csv\"\nmodes = 12\n",
        ),
    ];
    for (label, table) in sources {
        let s = summary(
            label,
            &case(table),
            &[("c.mtx", mm.as_str()), ("nodes.csv", NODES)],
        );
        let e = &s["elastic"];
        let max = e["max_deflection_m"].as_f64().unwrap();
        let residual = e["residual"].as_f64().unwrap();
        let p = s["max_pressure_pa"].as_f64().unwrap();
        eprintln!(
            "{label}: max deflection {max:.3e} m, {} iterations, residual {residual:.1e}, p_max {p:.4e} (rigid {p_rigid:.4e})",
            e["iterations"]
        );
        assert!(max > 1e-8, "{label}: the bore deforms");
        assert!(residual <= 1e-8, "{label}: elastic tolerance");
        if let Some(r) = s.get("load_residual") {
            assert!(r.as_f64().unwrap() <= 1e-9);
        }
        assert_ne!(p, p_rigid);
    }
}

#[test]
fn an_imported_bore_shape_opens_the_gap() {
    let rigid = summary("shape-none", &case(""), &[]);
    // 5 µm of extra gap everywhere, given at one z (uniform along z).
    let shape = "theta_deg,z_m,dh_m\n0,0,5e-6\n120,0,5e-6\n240,0,5e-6\n";
    let text = case("").replace(
        "[lubricant]",
        "[bearing.profile]\nshape = \"bore.csv\"\n\n[lubricant]",
    );
    let shaped = summary("shape-uniform", &text, &[("bore.csv", shape)]);
    let (h0, h1) = (
        rigid["min_film_m"].as_f64().unwrap(),
        shaped["min_film_m"].as_f64().unwrap(),
    );
    // A uniform extra gap is a larger clearance: the journal sinks deeper
    // under the same load, but the film stays thicker than without it.
    assert!(h1 > h0, "{h1} vs {h0}");
}

/// Runs `text` with `files` and checks the one-line error at `key` naming `what`.
fn rejects(label: &str, text: &str, files: &[(&str, &str)], key: &str, what: &str) {
    let dir = TempDir::new(label);
    for (name, body) in files {
        dir.write(name, body);
    }
    let file = dir.write(&format!("{label}.toml"), text);
    let out = bigend_to(
        &["run", &file.display().to_string()],
        &dir.path().join("out"),
    );
    let line = check_error(&out, &file.display().to_string(), key, what);
    eprintln!("{line}");
}

const IMPORT: &str = "[elastic]\nmodel = \"import\"\nmatrix = \"c.mtx\"\nnodes = \"nodes.csv\"\n";

#[test]
fn bad_compliances_name_file_and_line() {
    let text = case(IMPORT);
    let mm = matrix_market();
    let unsymmetric = "%%MatrixMarket matrix coordinate real general\n12 12 13\n\
        1 1 2e-9\n2 2 2e-9\n3 3 2e-9\n4 4 2e-9\n5 5 2e-9\n6 6 2e-9\n7 7 2e-9\n\
        8 8 2e-9\n9 9 2e-9\n10 10 2e-9\n11 11 2e-9\n12 12 2e-9\n1 2 1e-9\n";
    rejects(
        "mm-unsym",
        &text,
        &[("c.mtx", unsymmetric), ("nodes.csv", NODES)],
        "elastic.matrix",
        "not symmetric",
    );
    let indefinite = mm.replacen("1 1 2e-9", "1 1 -2e-9", 1);
    rejects(
        "mm-indef",
        &text,
        &[("c.mtx", &indefinite), ("nodes.csv", NODES)],
        "elastic.matrix",
        "not positive semidefinite",
    );
    let garbled = mm.replacen("2 2 2e-9", "2 2 two", 1);
    rejects(
        "mm-parse",
        &text,
        &[("c.mtx", &garbled), ("nodes.csv", NODES)],
        "elastic.matrix",
        "line",
    );
    let short_nodes: String = NODES.lines().take(12).collect::<Vec<_>>().join("\n");
    rejects(
        "mm-sizes",
        &text,
        &[("c.mtx", &mm), ("nodes.csv", &short_nodes)],
        "elastic",
        "nodes",
    );
    // Nodes over half the width only: the film's far edge is not covered.
    let half = NODES
        .replace("0.025\n", "0.001\n")
        .replace(",-0.025", ",-0.001");
    rejects(
        "mm-cover",
        &text,
        &[("c.mtx", &mm), ("nodes.csv", &half)],
        "elastic.nodes",
        "outside the FE node cover",
    );
    rejects(
        "mm-missing",
        &text,
        &[("nodes.csv", NODES)],
        "elastic.matrix",
        "c.mtx",
    );
}

#[test]
fn bad_elastic_keys_name_the_key() {
    rejects(
        "el-model",
        &case("[elastic]\nmodel = \"rubber\"\n"),
        &[],
        "elastic.model",
        "unknown model",
    );
    rejects(
        "el-foreign",
        &case(
            "[elastic]\nmodel = \"ring\"\nmodulus = 1e9\nring_thickness = 0.01\nliner_modulus = 1e9\n",
        ),
        &[],
        "elastic.liner_modulus",
        "does not apply",
    );
    rejects(
        "el-missing",
        &case("[elastic]\nmodel = \"winkler\"\nliner_thickness = 1e-3\n"),
        &[],
        "elastic.liner_modulus",
        "missing",
    );
    rejects(
        "el-negative",
        &case("[elastic]\nmodel = \"ring\"\nmodulus = -1e9\nring_thickness = 0.01\n"),
        &[],
        "elastic.modulus",
        "positive",
    );
    rejects(
        "el-inertia-steady",
        &case(&format!("{IMPORT}inertia_loads = \"i.csv\"\n")),
        &[],
        "elastic.inertia_loads",
        "cycle",
    );
}

/// Modal truncation of the imported compliance against its full matrix on
/// the film grid: the peak pressure and the load of the steady point (a
/// prescribed position) per kept mode count (printed: the table of the note); all 12
/// modes equal the full matrix to the elastic tolerance's effect (1e-6).
#[test]
fn modal_truncation_converges_to_the_full_matrix() {
    let mm = matrix_market();
    let files = [("c.mtx", mm.as_str()), ("nodes.csv", NODES)];
    let run = |label: &str, reduction: &str| {
        let s = summary(label, &case(&format!("{IMPORT}{reduction}\n")), &files);
        (
            s["max_pressure_pa"].as_f64().unwrap(),
            s["load_n"].as_f64().unwrap(),
        )
    };
    let full = run("trunc-full", "full = true");
    let mut errors = Vec::new();
    for m in [1, 2, 4, 8, 12] {
        let (p, e) = run(&format!("trunc-{m}"), &format!("modes = {m}"));
        let (dp, de) = ((p - full.0).abs() / full.0, (e - full.1).abs() / full.1);
        eprintln!("modes {m:>2}: |Δp_max|/p_max {dp:.2e}, |ΔW|/W {de:.2e}");
        errors.push(dp.max(de));
    }
    assert!(errors[4] <= 1e-6, "all modes vs full: {}", errors[4]);
    assert!(errors[0] > 10.0 * errors[4]);
}

/// `bigend compare --elastic rigid,case` runs the case rigid and with its
/// own compliance, one folder each.
#[test]
fn compare_runs_rigid_against_the_case_compliance() {
    let dir = TempDir::new("el-compare");
    let file = dir.write(
        "el-compare.toml",
        &case("[elastic]\nmodel = \"winkler\"\nliner_thickness = 1e-3\nliner_modulus = 1e9\n"),
    );
    let out_dir = dir.path().join("out");
    let out = bigend_to(
        &[
            "compare",
            &file.display().to_string(),
            "--elastic",
            "rigid,case",
        ],
        &out_dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = |run: &str| -> serde_json::Value {
        let text =
            std::fs::read_to_string(out_dir.join(run).join("summary.json")).expect("summary");
        serde_json::from_str(&text).expect("json")
    };
    assert!(summary("rigid").get("elastic").is_none());
    assert_eq!(summary("case")["elastic"]["model"], "winkler");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("elastic passes"), "{stdout}");
    let bad = bigend_to(
        &["compare", &file.display().to_string(), "--elastic", "soft"],
        &out_dir,
    );
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && stderr.starts_with("error: --elastic: unknown elastic choice"),
        "{stderr}"
    );
}
