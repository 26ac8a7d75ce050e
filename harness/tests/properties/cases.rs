//! Generators of valid cases: steady and cycle, with every table of a case
//! file and every data file a case can name (cylinder-pressure curve, load
//! diagram, bore shape, FE compliance and its nodes, inertia loads,
//! fretting history), all on coarse grids so that a run takes milliseconds.

use std::path::{Path, PathBuf};

use bigend_harness::case::{Case, CaseIssue, MemoryFiles};
use proptest::prelude::*;
use toml::{Table, Value};

/// The folder the in-memory data files are resolved against.
pub const DIR: &str = "case-dir";

/// A case file as tables, with the data files it names.
#[derive(Debug, Clone)]
pub struct CaseFiles {
    /// The TOML tables.
    pub table: Table,
    /// Data files: name (relative to the case's folder) and text.
    pub files: Vec<(String, String)>,
}

impl CaseFiles {
    /// The case file's text.
    pub fn toml(&self) -> String {
        toml::to_string(&self.table).expect("a TOML table serialises")
    }

    /// Validates the case with its data files in memory, under [`DIR`].
    pub fn parse(&self) -> Result<Case, CaseIssue> {
        let files = self
            .files
            .iter()
            .fold(MemoryFiles::new(), |f, (name, text)| {
                f.with(Path::new(DIR).join(name), text.clone())
            });
        Case::from_toml_with(&self.toml(), Path::new(DIR), &[], &files)
    }

    /// Writes `case.toml` and the data files into `dir`; the case file's path.
    pub fn write(&self, dir: &Path) -> PathBuf {
        std::fs::create_dir_all(dir).expect("case folder");
        for (name, text) in &self.files {
            std::fs::write(dir.join(name), text).expect("data file");
        }
        let path = dir.join("case.toml");
        std::fs::write(&path, self.toml()).expect("case file");
        path
    }

    /// The value at `path` (`table.key`, `supply[0].key`, `cycle.wear_update.updates`).
    pub fn get(&self, path: &str) -> Option<&Value> {
        let (parent, key) = split(path);
        lookup(&self.table, parent)?.get(key)
    }

    /// Sets the value at `path` (its table must exist).
    pub fn set(&mut self, path: &str, value: Value) {
        let (parent, key) = split(path);
        let t = lookup_mut(&mut self.table, parent).expect("the table exists");
        t.insert(key.to_owned(), value);
    }

    /// Removes the value at `path`.
    pub fn remove(&mut self, path: &str) {
        let (parent, key) = split(path);
        if let Some(t) = lookup_mut(&mut self.table, parent) {
            t.remove(key);
        }
    }

    /// The text of data file `name`.
    pub fn file_mut(&mut self, name: &str) -> &mut String {
        &mut self
            .files
            .iter_mut()
            .find(|(n, _)| n == name)
            .expect("the case has the file")
            .1
    }

    /// Every key path of the case (tables and array-of-table entries included).
    pub fn paths(&self) -> Vec<String> {
        let mut out = Vec::new();
        collect(&self.table, "", &mut out);
        out
    }
}

fn split(path: &str) -> (&str, &str) {
    path.rsplit_once('.').unwrap_or(("", path))
}

/// The table at `path` (`""` the root, `supply[1]` an array entry).
fn lookup<'t>(root: &'t Table, path: &str) -> Option<&'t Table> {
    path.split('.')
        .filter(|s| !s.is_empty())
        .try_fold(root, |t, seg| match seg.split_once('[') {
            Some((name, index)) => {
                let i: usize = index.trim_end_matches(']').parse().ok()?;
                t.get(name)?.as_array()?.get(i)?.as_table()
            }
            None => t.get(seg)?.as_table(),
        })
}

fn lookup_mut<'t>(root: &'t mut Table, path: &str) -> Option<&'t mut Table> {
    path.split('.')
        .filter(|s| !s.is_empty())
        .try_fold(root, |t, seg| match seg.split_once('[') {
            Some((name, index)) => {
                let i: usize = index.trim_end_matches(']').parse().ok()?;
                t.get_mut(name)?.as_array_mut()?.get_mut(i)?.as_table_mut()
            }
            None => t.get_mut(seg)?.as_table_mut(),
        })
}

fn collect(t: &Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(inner) => collect(inner, &path, out),
            Value::Array(items) if items.iter().all(Value::is_table) && !items.is_empty() => {
                for (i, item) in items.iter().enumerate() {
                    collect(
                        item.as_table().expect("a table"),
                        &format!("{path}[{i}]"),
                        out,
                    );
                }
            }
            _ => out.push(path),
        }
    }
}

fn table(pairs: Vec<(&str, Value)>) -> Table {
    pairs.into_iter().map(|(k, v)| (k.to_owned(), v)).collect()
}

fn s(x: &str) -> Value {
    Value::String(x.to_owned())
}

fn f(x: f64) -> Value {
    Value::Float(x)
}

fn i(x: i64) -> Value {
    Value::Integer(x)
}

/// What a generated bearing looks like, for the data files that depend on it.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    length: f64,
}

fn bearing() -> impl Strategy<Value = (Table, Geometry)> {
    (
        0.03f64..0.08,
        0.3f64..1.0,
        5e-4f64..2e-3,
        any::<bool>(),
        prop_oneof![Just(0.0), 1e4f64..1e5],
        prop::option::of((0.0f64..150.0, 1.2e-5f64..2.5e-5)),
        prop::option::of((0.0f64..5e-6, 0.0f64..60.0, 0.0f64..5e-6, 1e-3f64..5e-3)),
    )
        .prop_map(
            |(diameter, ld, c_over_r, sealed, ambient, thermal, profile)| {
                let length = ld * diameter;
                let mut t = table(vec![
                    ("diameter", f(diameter)),
                    ("length", f(length)),
                    ("radial_clearance", f(c_over_r * diameter / 2.0)),
                    (
                        "axial_boundary",
                        s(if sealed { "sealed" } else { "ambient" }),
                    ),
                    ("ambient_pressure", f(ambient)),
                ]);
                if let Some((rise, alpha_rod)) = thermal {
                    t.insert(
                        "thermal".into(),
                        Value::Table(table(vec![
                            ("temperature_rise", f(rise)),
                            ("alpha_rod", f(alpha_rod)),
                            ("alpha_pin", f(1.2e-5)),
                        ])),
                    );
                }
                if let Some((lemon, angle, crush, width)) = profile {
                    t.insert(
                        "profile".into(),
                        Value::Table(table(vec![
                            ("lemon_depth", f(lemon)),
                            ("lemon_angle_deg", f(angle)),
                            ("crush_depth", f(crush)),
                            ("crush_width", f(width)),
                        ])),
                    );
                }
                (t, Geometry { length })
            },
        )
}

/// `[model]`, `[surface]` (when a model needs it) and `[damage]`-relevant choices.
fn models(cycle: bool) -> impl Strategy<Value = (Table, Option<Table>)> {
    (
        prop_oneof![Just("complementarity"), Just("p-theta")],
        prop_oneof![Just("none"), Just("greenwood-tripp"), Just("linear")],
        any::<bool>(),
        0usize..4,
        prop_oneof![Just("content"), Just("full-film")],
    )
        .prop_map(move |(cavitation, asperity, patir_cheng, damage, shear)| {
            let mut model = table(vec![
                ("cavitation", s(cavitation)),
                ("asperity", s(asperity)),
                (
                    "flow_factors",
                    s(if patir_cheng { "patir-cheng" } else { "none" }),
                ),
            ]);
            if cycle {
                // Archard wear needs asperity contact.
                let laws: &[&str] = match (damage, asperity) {
                    (0, _) => &[],
                    (1, _) | (_, "none") => &["cdi"],
                    (2, _) => &["archard"],
                    _ => &["cdi", "archard"],
                };
                if !laws.is_empty() {
                    model.insert(
                        "damage".into(),
                        Value::Array(laws.iter().map(|l| s(l)).collect()),
                    );
                }
            }
            let mut surface = table(vec![("cavitated_shear", s(shear))]);
            if asperity == "greenwood-tripp" || patir_cheng {
                surface.insert("roughness".into(), f(1e-6));
            }
            if asperity == "greenwood-tripp" {
                for (k, v) in [
                    ("asperity_radius", f(1e-5)),
                    ("roughness_parameter", f(0.04)),
                    ("elastic_modulus_journal", f(2.1e11)),
                    ("poisson_ratio_journal", f(0.3)),
                    ("elastic_modulus_bore", f(2.1e11)),
                    ("poisson_ratio_bore", f(0.3)),
                ] {
                    surface.insert(k.into(), v);
                }
            }
            if asperity == "linear" {
                surface.insert("contact_threshold".into(), f(1e-6));
                surface.insert("contact_stiffness".into(), f(1e13));
            }
            if asperity != "none" {
                surface.insert("boundary_friction".into(), f(0.1));
            }
            (model, Some(surface))
        })
}

fn supply(cycle: bool) -> impl Strategy<Value = Table> {
    let kinds = if cycle { 3usize } else { 2 };
    (0..kinds, 0.0f64..360.0, prop_oneof![Just(0.0), 1e4f64..3e5]).prop_map(
        |(kind, angle, pressure)| {
            let mut t = table(vec![("angle_deg", f(angle)), ("pressure", f(pressure))]);
            match kind {
                0 => {
                    t.insert("kind".into(), s("axial-groove"));
                }
                k => {
                    t.insert(
                        "kind".into(),
                        s(if k == 1 { "hole" } else { "crankpin-hole" }),
                    );
                    t.insert("diameter".into(), f(0.002));
                }
            }
            t
        },
    )
}

/// `[elastic]` and its data files: rigid, a Winkler liner, the thin ring,
/// or an FE import (a small compliance on 16 surface nodes, with inertia
/// loads in a cycle case).
fn elastic(cycle: bool, geometry: Geometry) -> impl Strategy<Value = (Table, Files)> {
    (0usize..4, 0usize..3).prop_map(move |(model, reduction)| match model {
        0 => (table(vec![("model", s("rigid"))]), vec![]),
        1 => (
            table(vec![
                ("model", s("winkler")),
                ("liner_thickness", f(1e-3)),
                ("liner_modulus", f(1e11)),
            ]),
            vec![],
        ),
        2 => (
            table(vec![
                ("model", s("ring")),
                ("modulus", f(2.1e11)),
                ("ring_thickness", f(0.02)),
                ("ring_orders", i(4)),
            ]),
            vec![],
        ),
        _ => {
            let (matrix, nodes) = fe_files(geometry.length);
            let mut t = table(vec![
                ("model", s("import")),
                ("matrix", s("c.mtx")),
                ("nodes", s("nodes.csv")),
            ]);
            match reduction {
                0 => t.insert("modes".into(), i(3)),
                1 => t.insert("energy".into(), f(0.99)),
                _ => t.insert("full".into(), Value::Boolean(true)),
            };
            let mut files = vec![
                ("c.mtx".to_owned(), matrix),
                ("nodes.csv".to_owned(), nodes),
            ];
            if cycle {
                t.insert("inertia_loads".into(), s("inertia.csv"));
                files.push(("inertia.csv".into(), inertia_file()));
            }
            (t, files)
        }
    })
}

type Files = Vec<(String, String)>;

/// FE surface nodes: 8 angles × 2 axial rows at the edges of a bearing of
/// length `length`.
pub const FE_NODES: usize = 16;

/// A small symmetric positive definite compliance (Matrix Market,
/// coordinate, symmetric: a diagonal with a weak coupling of neighbours)
/// and its node CSV.
fn fe_files(length: f64) -> (String, String) {
    let n = FE_NODES;
    let mut matrix = format!(
        "%%MatrixMarket matrix coordinate real symmetric\n{n} {n} {}\n",
        2 * n - 1
    );
    for k in 1..=n {
        matrix += &format!("{k} {k} 2e-13\n");
    }
    for k in 2..=n {
        matrix += &format!("{k} {} -5e-14\n", k - 1);
    }
    let mut nodes = String::from("node,theta_deg,z_m\n");
    for k in 0..n {
        let z = if k % 2 == 0 { -0.5 } else { 0.5 } * length;
        nodes += &format!("{},{},{z}\n", k + 1, (k / 2) as f64 * 45.0);
    }
    (matrix, nodes)
}

fn inertia_file() -> String {
    let mut text = String::from("crank_deg,node,force_n\n");
    for crank in [0.0, 360.0] {
        for k in 1..=FE_NODES {
            text += &format!("{crank},{k},{}\n", 50.0 * (k as f64).cos());
        }
    }
    text
}

/// A bore shape: a lemon-like opening on a 12 × 2 point grid over the
/// bearing length.
fn bore_shape(length: f64, depth: f64) -> String {
    let mut text = String::from("theta_deg,z_m,dh_m\n");
    for k in 0..12 {
        let theta = k as f64 * 30.0;
        for z in [-0.5 * length, 0.5 * length] {
            let dh = depth * (1.0 - theta.to_radians().cos().abs());
            text += &format!("{theta},{z},{dh}\n");
        }
    }
    text
}

/// A fretting history of 4 shell-back nodes over 3 steps.
fn fretting(pressure: f64) -> String {
    let mut text = String::from("node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m\n");
    for node in 1..=4 {
        for step in 0..3 {
            text += &format!(
                "{node},{},0.0,{step},{},{},{}\n",
                node * 60,
                step * 240,
                pressure * node as f64,
                1e-7 * step as f64
            );
        }
    }
    text
}

/// The tables and files shared by both kinds.
fn common(cycle: bool) -> impl Strategy<Value = CaseFiles> {
    bearing().prop_flat_map(move |(bearing, geometry)| {
        (
            Just(bearing),
            models(cycle),
            8i64..20,
            3i64..7,
            prop::collection::vec(supply(cycle), 1..3),
            elastic(cycle, geometry),
            prop::option::of(0.0f64..5e-6),
            prop::option::of(1e5f64..1e7),
            (
                prop_oneof![Just("centred"), Just("upwind")],
                0.005f64..0.05,
                prop_oneof![Just("min"), Just("fischer-burmeister")],
            ),
            Just(geometry),
        )
            .prop_map(
                move |(
                    mut bearing,
                    (model, surface),
                    nt,
                    nz,
                    supplies,
                    (elastic, mut files),
                    shape,
                    fretting_pressure,
                    (couette, viscosity, pair_function),
                    geometry,
                )| {
                    if let Some(depth) = shape {
                        let profile = bearing
                            .entry("profile")
                            .or_insert_with(|| Value::Table(Table::new()));
                        profile
                            .as_table_mut()
                            .expect("a table")
                            .insert("shape".into(), s("bore.csv"));
                        files.push(("bore.csv".into(), bore_shape(geometry.length, depth)));
                    }
                    let mut t = table(vec![
                        (
                            "case",
                            Value::Table(table(vec![
                                ("name", s("prop")),
                                ("kind", s(if cycle { "cycle" } else { "steady" })),
                            ])),
                        ),
                        ("bearing", Value::Table(bearing)),
                        (
                            "lubricant",
                            Value::Table(table(vec![("viscosity", f(viscosity))])),
                        ),
                        (
                            "grid",
                            Value::Table(table(vec![("circumferential", i(nt)), ("axial", i(nz))])),
                        ),
                        ("model", Value::Table(model)),
                        (
                            "solver",
                            Value::Table(table(vec![
                                ("couette", s(couette)),
                                ("pair_function", s(pair_function)),
                                ("max_iterations", i(100)),
                            ])),
                        ),
                        ("elastic", Value::Table(elastic)),
                        (
                            "supply",
                            Value::Array(supplies.into_iter().map(Value::Table).collect()),
                        ),
                    ]);
                    if let Some(surface) = surface {
                        t.insert("surface".into(), Value::Table(surface));
                    }
                    if let Some(p) = fretting_pressure {
                        t.insert(
                            "damage".into(),
                            Value::Table(table(vec![("fretting_history", s("fretting.csv"))])),
                        );
                        files.push(("fretting.csv".into(), fretting(p)));
                    }
                    CaseFiles { table: t, files }
                },
            )
    })
}

/// A valid steady case: prescribed position or load.
pub fn steady_case() -> impl Strategy<Value = CaseFiles> {
    (
        common(false),
        prop_oneof![Just(-1.0), 500.0f64..5000.0, 5000.0f64..50000.0],
        prop_oneof![Just(0.0), -3000.0f64..3000.0, 1000.0f64..5000.0],
        prop_oneof![0.0f64..0.85, 0.85f64..0.98],
        0.0f64..360.0,
    )
        .prop_map(|(mut c, load, speed, eps, angle)| {
            let mut steady = table(vec![("speed_rpm", f(speed))]);
            if load > 0.0 && speed != 0.0 {
                let a = angle.to_radians();
                steady.insert(
                    "load_n".into(),
                    Value::Array(vec![f(load * a.cos()), f(load * a.sin())]),
                );
            } else {
                steady.insert("eccentricity_ratio".into(), f(eps));
                steady.insert("eccentricity_angle_deg".into(), f(angle));
            }
            c.table.insert("steady".into(), Value::Table(steady));
            c
        })
}

/// A valid cycle case: a cylinder-pressure curve or a load diagram (with
/// or without the relative speed), coarse steps, one or two cycles.
pub fn cycle_case() -> impl Strategy<Value = CaseFiles> {
    (
        common(true),
        0usize..3,
        prop::collection::vec(0.0f64..1.0, 4..13),
        prop_oneof![Just(45.0), Just(60.0), Just(90.0)],
        1i64..3,
        any::<bool>(),
        1000.0f64..4000.0,
        any::<bool>(),
    )
        .prop_map(|(mut c, load, values, step, cycles, bdf2, rpm, wear)| {
            c.table.insert(
                "engine".into(),
                Value::Table(table(vec![
                    ("speed_rpm", f(rpm)),
                    ("crank_radius", f(0.04)),
                    ("rod_length", f(0.14)),
                    ("piston_diameter", f(0.08)),
                    ("reciprocating_mass", f(0.5)),
                    ("rotating_mass", f(0.4)),
                ])),
            );
            let spacing = 720.0 / values.len() as f64;
            let (key, name, text) = match load {
                0 => {
                    let mut text = String::from("# cylinder pressure\ncrank_deg,pressure_pa\n");
                    for (k, v) in values.iter().enumerate() {
                        text += &format!("{},{}\n", k as f64 * spacing, v * 3e6);
                    }
                    ("cylinder_pressure", "p.csv", text)
                }
                with_omega => {
                    let omega = rpm * core::f64::consts::TAU / 60.0;
                    let mut text = String::from(if with_omega == 2 {
                        "crank_deg,wx_n,wy_n,omega_rel_rad_s\n"
                    } else {
                        "crank_deg,wx_n,wy_n\n"
                    });
                    for (k, v) in values.iter().enumerate() {
                        let a = k as f64 * spacing;
                        text += &format!("{a},{},{}", 3000.0 * v + 200.0, -800.0 * v);
                        if with_omega == 2 {
                            text += &format!(",{}", omega * (1.0 + 0.2 * v));
                        }
                        text += "\n";
                    }
                    ("diagram", "w.csv", text)
                }
            };
            c.table
                .insert("load".into(), Value::Table(table(vec![(key, s(name))])));
            c.files.push((name.into(), text));
            let mut cycle = table(vec![
                ("step_deg", f(step)),
                (
                    "integrator",
                    s(if bdf2 { "bdf2" } else { "backward-euler" }),
                ),
                ("max_cycles", i(cycles)),
                ("max_step_halvings", i(2)),
            ]);
            let archard = c
                .get("model.damage")
                .and_then(Value::as_array)
                .is_some_and(|laws| laws.iter().any(|l| l.as_str() == Some("archard")));
            if wear && archard {
                cycle.insert(
                    "wear_update".into(),
                    Value::Table(table(vec![
                        ("updates", i(1)),
                        ("cycles_per_update", f(1e3)),
                    ])),
                );
            }
            c.table.insert("cycle".into(), Value::Table(cycle));
            c
        })
}

/// A valid case of either kind.
pub fn any_case() -> impl Strategy<Value = CaseFiles> {
    prop_oneof![steady_case(), cycle_case()]
}
