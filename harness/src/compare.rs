//! Method comparisons: one case run under several settings, side by side.
//!
//! `bigend compare CASE.toml --cavitation p-theta,complementarity --couette
//! centred,upwind --asperity none,greenwood-tripp --flow-factors
//! none,patir-cheng` runs the case once per combination of the values given
//! (the Cartesian product of the axes, first axis slowest). An axis that is
//! not given keeps the case's own value. The first combination is the
//! baseline the others are compared with.
//!
//! ## Axes
//!
//! An [`Axis`] is one case setting that can be varied: its name (the option
//! `--<name>` and the key in `comparison.json`), the case key it stands for,
//! how a name parses into an [`AxisValue`] (with the case file's own error
//! messages) and how a value is applied to a [`Case`]. An axis of a
//! plug-in with `[surface]` keys (asperity, flow factors) also lists its
//! values in [`surface_plugins`], so that the case is loaded for them. Adding
//! an axis (a damage law) is one variant in [`Axis`] (with its arms in
//! [`Axis::name`], [`Axis::case_key`], [`Axis::known_names`], [`Axis::parse`],
//! [`Axis::value_of`]),
//! one in [`AxisValue`] (arms in [`AxisValue::name`], [`AxisValue::apply`]),
//! and one option of `bigend compare` in [`crate::cli`].
//!
//! ## Rows
//!
//! The compared quantities are the numeric leaves of `summary.json`, in its
//! order, named by their JSON path (`load_vector_n[0]`,
//! `max_pressure_at.theta_deg`): the [`Summary`](crate::report::Summary) struct is the only field
//! list. The leaves in [`COST_KEYS`] (wall time, iteration counts) measure the
//! cost of a run rather than its result; they are listed per run, without
//! differences.

use core::fmt::Write as _;
use std::path::Path;

use bigend_kernel::film::CouetteScheme;
use serde::Serialize;
use serde::de::{DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};

use crate::case::{
    Asperity, COUETTE_SCHEMES, Case, Cavitation, ElasticInput, FlowFactorModel, Linear, Plugin,
    couette_name, parse_couette, two_digit_exponent,
};
use crate::error::Error;
use crate::run::{Outputs, run_case};

/// A case setting that `bigend compare` can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// The cavitation formulation (`model.cavitation`).
    Cavitation,
    /// The Couette scheme (`solver.couette`).
    Couette,
    /// The asperity contact model (`model.asperity`).
    Asperity,
    /// The average-flow model (`model.flow_factors`).
    FlowFactors,
    /// The linear solver of the complementarity Newton (`solver.linear`).
    Linear,
    /// The compliance (`[elastic]`): rigid, or the case's own.
    Elastic,
}

/// A value of the elastic axis: a rigid bore, or the case's own compliance
/// (a compliance needs its parameters, so only the case can give one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElasticChoice {
    /// `elastic.model = "rigid"` (the imported bore shape stays: it is geometry).
    Rigid,
    /// The case's `[elastic]` table as it is.
    Case,
}

impl ElasticChoice {
    /// The names, as `--elastic` takes them.
    pub const NAMES: [&'static str; 2] = ["rigid", "case"];

    fn name(self) -> &'static str {
        match self {
            Self::Rigid => "rigid",
            Self::Case => "case",
        }
    }

    fn parse(name: &str) -> Result<Self, String> {
        match name {
            "rigid" => Ok(Self::Rigid),
            "case" => Ok(Self::Case),
            other => Err(format!(
                "unknown elastic choice {other:?} (known: rigid, case: the case's own [elastic])"
            )),
        }
    }
}

impl Axis {
    /// Every axis, in the order of the options and of the run labels.
    pub const ALL: [Self; 6] = [
        Self::Cavitation,
        Self::Couette,
        Self::Asperity,
        Self::FlowFactors,
        Self::Linear,
        Self::Elastic,
    ];

    /// The axis name: the option is `--<name>`, the key in `comparison.json`
    /// is `<name>`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cavitation => "cavitation",
            Self::Couette => "couette",
            Self::Asperity => "asperity",
            Self::FlowFactors => "flow-factors",
            Self::Linear => "linear",
            Self::Elastic => "elastic",
        }
    }

    /// The case-file key the axis sets.
    pub fn case_key(self) -> &'static str {
        match self {
            Self::Cavitation => "model.cavitation",
            Self::Couette => "solver.couette",
            Self::Asperity => "model.asperity",
            Self::FlowFactors => "model.flow_factors",
            Self::Linear => "solver.linear",
            Self::Elastic => "elastic.model",
        }
    }

    /// The value called `name`, with the case file's message for an unknown name.
    ///
    /// # Errors
    /// For example `unknown formulation "foo" (known: complementarity, p-theta)`.
    pub fn parse(self, name: &str) -> Result<AxisValue, String> {
        match self {
            Self::Cavitation => Cavitation::parse(name).map(AxisValue::Cavitation),
            Self::Couette => parse_couette(name).map(AxisValue::Couette),
            Self::Asperity => Asperity::parse(name).map(AxisValue::Asperity),
            Self::FlowFactors => FlowFactorModel::parse(name).map(AxisValue::FlowFactors),
            Self::Linear => Linear::parse(name).map(AxisValue::Linear),
            Self::Elastic => ElasticChoice::parse(name).map(AxisValue::Elastic),
        }
    }

    /// The names of every value the axis knows.
    pub fn known_names(self) -> Vec<&'static str> {
        match self {
            Self::Cavitation => Cavitation::ALL.map(Cavitation::name).to_vec(),
            Self::Couette => COUETTE_SCHEMES.map(couette_name).to_vec(),
            Self::Asperity => Asperity::ALL.map(Asperity::name).to_vec(),
            Self::FlowFactors => FlowFactorModel::ALL.map(FlowFactorModel::name).to_vec(),
            Self::Linear => Linear::ALL.map(Linear::name).to_vec(),
            Self::Elastic => ElasticChoice::NAMES.to_vec(),
        }
    }

    /// The value `case` has on this axis.
    pub fn value_of(self, case: &Case) -> AxisValue {
        match self {
            Self::Cavitation => AxisValue::Cavitation(case.cavitation),
            Self::Couette => AxisValue::Couette(case.solver.couette),
            Self::Asperity => AxisValue::Asperity(case.asperity),
            Self::FlowFactors => AxisValue::FlowFactors(case.flow_factors),
            Self::Linear => AxisValue::Linear(case.solver.linear),
            Self::Elastic => AxisValue::Elastic(if case.elastic == ElasticInput::Rigid {
                ElasticChoice::Rigid
            } else {
                ElasticChoice::Case
            }),
        }
    }
}

/// A value on an [`Axis`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisValue {
    /// A cavitation formulation.
    Cavitation(Cavitation),
    /// A Couette scheme.
    Couette(CouetteScheme),
    /// An asperity contact model.
    Asperity(Asperity),
    /// An average-flow model.
    FlowFactors(FlowFactorModel),
    /// A linear solver.
    Linear(Linear),
    /// Rigid or the case's compliance.
    Elastic(ElasticChoice),
}

impl AxisValue {
    /// The axis the value lies on.
    pub fn axis(self) -> Axis {
        match self {
            Self::Cavitation(_) => Axis::Cavitation,
            Self::Couette(_) => Axis::Couette,
            Self::Asperity(_) => Axis::Asperity,
            Self::FlowFactors(_) => Axis::FlowFactors,
            Self::Linear(_) => Axis::Linear,
            Self::Elastic(_) => Axis::Elastic,
        }
    }

    /// The value's name, as in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cavitation(c) => c.name(),
            Self::Couette(s) => couette_name(s),
            Self::Asperity(a) => a.name(),
            Self::FlowFactors(f) => f.name(),
            Self::Linear(l) => l.name(),
            Self::Elastic(e) => e.name(),
        }
    }

    /// Sets the value in `case`.
    pub fn apply(self, case: &mut Case) {
        match self {
            Self::Cavitation(c) => case.cavitation = c,
            Self::Couette(s) => case.solver.couette = s,
            Self::Asperity(a) => case.asperity = a,
            Self::FlowFactors(f) => case.flow_factors = f,
            Self::Linear(l) => case.solver.linear = l,
            Self::Elastic(ElasticChoice::Rigid) => case.elastic = ElasticInput::Rigid,
            Self::Elastic(ElasticChoice::Case) => {}
        }
    }
}

/// The values given for one axis, in the order given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AxisValues {
    /// The axis.
    pub axis: Axis,
    /// Its values: at least one, no duplicates.
    pub values: Vec<AxisValue>,
}

impl AxisValues {
    /// Parses a comma-separated list of names (`p-theta,complementarity`;
    /// blanks around names are ignored).
    ///
    /// # Errors
    /// [`Error::Argument`] for the option `--<axis name>`: an unknown name
    /// (with the case file's message), an empty name, or a name given twice.
    pub fn parse(axis: Axis, list: &str) -> Result<Self, Error> {
        let fail = |message: String| Error::Argument {
            option: format!("--{}", axis.name()),
            message,
        };
        let mut values: Vec<AxisValue> = Vec::new();
        for name in list.split(',').map(str::trim) {
            let value = axis.parse(name).map_err(fail)?;
            if values.contains(&value) {
                return Err(fail(format!("{name:?} is given twice")));
            }
            values.push(value);
        }
        Ok(Self { axis, values })
    }
}

/// The plug-ins with `[surface]` keys (asperity and flow-factor models)
/// that `axes` run besides the case's own: the case must be loaded for them
/// ([`Case::load_for`]) so that their `[surface]` keys are accepted and
/// checked before the first run.
pub fn surface_plugins(axes: &[AxisValues]) -> Vec<Plugin> {
    axes.iter()
        .flat_map(|a| &a.values)
        .filter_map(|v| match *v {
            AxisValue::Asperity(a) => Some(Plugin::Asperity(a)),
            AxisValue::FlowFactors(f) => Some(Plugin::FlowFactors(f)),
            AxisValue::Cavitation(_)
            | AxisValue::Couette(_)
            | AxisValue::Linear(_)
            | AxisValue::Elastic(_) => None,
        })
        .collect()
}

/// One run of a comparison: its label and the case it solves.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// The values of the given axes joined by `+` (`p-theta+upwind`); also
    /// the name of the run's output folder.
    pub label: String,
    /// The value of every axis in this run (given or the case's own), in
    /// [`Axis::ALL`] order.
    pub values: Vec<AxisValue>,
    /// The case with the values applied.
    pub case: Case,
}

/// The runs of a comparison: the Cartesian product of `axes` (first axis
/// slowest) applied to `base`. The first variant is the baseline. Without
/// axes, the one variant is `base` itself, labelled `"case"`.
pub fn variants(base: &Case, axes: &[AxisValues]) -> Vec<Variant> {
    let mut out = vec![(Vec::<AxisValue>::new(), base.clone())];
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|(given, case)| {
                axis.values.iter().map(move |&v| {
                    let mut given = given.clone();
                    given.push(v);
                    let mut case = case.clone();
                    v.apply(&mut case);
                    (given, case)
                })
            })
            .collect();
    }
    out.into_iter()
        .map(|(given, case)| Variant {
            label: if given.is_empty() {
                "case".to_owned()
            } else {
                given.iter().map(|v| v.name()).collect::<Vec<_>>().join("+")
            },
            values: Axis::ALL.map(|a| a.value_of(&case)).to_vec(),
            case,
        })
        .collect()
}

/// `summary.json` keys that measure the cost of a run, with their table
/// labels; listed per run in the cost block, not compared as quantities.
/// Keys absent from a summary (the load-balance counts of a prescribed
/// position) are left out.
pub const COST_KEYS: [(&str, &str); 13] = [
    ("wall_time_s", "wall time [s]"),
    ("newton_iterations", "film iterations"),
    ("krylov_iterations", "GMRES iterations"),
    ("load_balance_iterations", "load-balance iterations"),
    ("film_solves", "film solves"),
    ("film_iterations_total", "film iterations (all solves)"),
    ("total_newton_iterations", "film iterations (cycle)"),
    ("total_factorizations", "factorisations (cycle)"),
    ("total_krylov_iterations", "GMRES iterations (cycle)"),
    ("total_film_solves", "film solves (cycle)"),
    ("step_halvings", "step halvings"),
    ("elastic.iterations", "elastic passes"),
    ("total_elastic_iterations", "elastic passes (cycle)"),
];

/// The numeric leaves of `value` as serialized to JSON, in document order
/// (struct field order), named by their path (`a.b[1]`); `null` leaves (a
/// friction coefficient without load, a NaN) are kept as `None`. Strings and
/// booleans are skipped.
///
/// # Errors
/// The serializer's error (not expected for the harness records).
pub fn numeric_leaves<T: Serialize>(
    value: &T,
) -> Result<Vec<(String, Option<f64>)>, serde_json::Error> {
    let text = serde_json::to_string(value)?;
    let mut out = Vec::new();
    let mut de = serde_json::Deserializer::from_str(&text);
    Leaves {
        path: String::new(),
        out: &mut out,
    }
    .deserialize(&mut de)?;
    de.end()?;
    Ok(out)
}

/// Collects numeric leaves while walking JSON in document order (a
/// `serde_json::Value` would sort the keys).
struct Leaves<'a> {
    path: String,
    out: &'a mut Vec<(String, Option<f64>)>,
}

impl<'de> DeserializeSeed<'de> for Leaves<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Leaves<'_> {
    type Value = ();

    fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("JSON")
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }

    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }

    fn visit_i64<E>(self, v: i64) -> Result<(), E> {
        self.out.push((self.path, Some(v as f64)));
        Ok(())
    }

    fn visit_u64<E>(self, v: u64) -> Result<(), E> {
        self.out.push((self.path, Some(v as f64)));
        Ok(())
    }

    fn visit_f64<E>(self, v: f64) -> Result<(), E> {
        self.out.push((self.path, Some(v)));
        Ok(())
    }

    fn visit_unit<E>(self) -> Result<(), E> {
        self.out.push((self.path, None));
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0usize;
        while seq
            .next_element_seed(Leaves {
                path: format!("{}[{i}]", self.path),
                out: &mut *self.out,
            })?
            .is_some()
        {
            i += 1;
        }
        Ok(())
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            let path = if self.path.is_empty() {
                key
            } else {
                format!("{}.{key}", self.path)
            };
            map.next_value_seed(Leaves {
                path,
                out: &mut *self.out,
            })?;
        }
        Ok(())
    }
}

/// Whether a leaf path belongs to the cost block ([`COST_KEYS`]).
fn is_cost(path: &str) -> bool {
    COST_KEYS.iter().any(|(k, _)| *k == path)
}

/// The difference of one run's value from the baseline's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Difference {
    /// Label of the run.
    pub label: String,
    /// `x − x_baseline` (`null` when either is `null` or missing).
    pub abs: Option<f64>,
    /// `(x − x_baseline)/|x_baseline|`: 0 when both are equal, `null` when
    /// the baseline is 0 and `x` is not, or a value is missing.
    pub rel: Option<f64>,
}

/// One compared quantity: its value per run and the differences to the baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// JSON path in `summary.json` (`load_vector_n[0]`).
    pub name: String,
    /// Value per run, in run order (`None`: `null` or absent).
    pub values: Vec<Option<f64>>,
    /// Differences of the non-baseline runs, in run order.
    pub differences: Vec<Difference>,
}

/// `abs` and `rel` of `x` against `base`.
pub fn difference(base: Option<f64>, x: Option<f64>) -> (Option<f64>, Option<f64>) {
    match (base, x) {
        (Some(b), Some(x)) => {
            let abs = x - b;
            let rel = if abs == 0.0 {
                Some(0.0)
            } else if b == 0.0 {
                None
            } else {
                Some(abs / b.abs())
            };
            (
                Some(abs).filter(|a| a.is_finite()),
                rel.filter(|r| r.is_finite()),
            )
        }
        _ => (None, None),
    }
}

/// The value axes of `comparison.json`: an axis name and the values given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisRecord {
    /// Axis name (`cavitation`).
    pub name: &'static str,
    /// Case key it sets (`model.cavitation`).
    pub case_key: &'static str,
    /// The values given, in order.
    pub values: Vec<&'static str>,
}

/// One run in `comparison.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// Run label (also its folder).
    pub label: String,
    /// The value of every axis (`{"cavitation": "p-theta", "couette": "centred"}`).
    #[serde(serialize_with = "serialize_values")]
    pub values: Vec<AxisValue>,
    /// The run's `summary.json`, relative to the comparison folder.
    pub summary_file: String,
    /// Wall time of setup and solve, s.
    pub wall_time_s: f64,
    /// Cost counts of the run: the [`COST_KEYS`] other than the wall time
    /// that its summary has.
    #[serde(serialize_with = "serialize_pairs")]
    pub iterations: Vec<(&'static str, u64)>,
    /// The run's summary (the content of its `summary.json`).
    pub summary: serde_json::Value,
}

fn serialize_values<S: Serializer>(values: &[AxisValue], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(values.len()))?;
    for v in values {
        map.serialize_entry(v.axis().name(), v.name())?;
    }
    map.end()
}

fn serialize_pairs<S: Serializer>(pairs: &[(&'static str, u64)], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(pairs.len()))?;
    for (k, v) in pairs {
        map.serialize_entry(k, v)?;
    }
    map.end()
}

fn serialize_quantities<S: Serializer>(rows: &[Quantity], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(rows.len()))?;
    for q in rows {
        map.serialize_entry(&q.name, &q.differences)?;
    }
    map.end()
}

/// The content of `comparison.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Case name.
    pub case: String,
    /// Path of the case file.
    pub case_file: String,
    /// The axes given, in order.
    pub axes: Vec<AxisRecord>,
    /// Label of the baseline run (the first).
    pub baseline: String,
    /// The runs, baseline first.
    pub runs: Vec<RunRecord>,
    /// Per quantity (JSON path in `summary.json`, in its order), the
    /// difference of every non-baseline run to the baseline.
    #[serde(rename = "differences", serialize_with = "serialize_quantities")]
    pub quantities: Vec<Quantity>,
    /// Total wall time of all runs, s.
    pub wall_time_s: f64,
}

/// Runs every variant of `case` (read from `file`) along `axes`, writing
/// each run's `DIR/<label>/summary.json`; `progress` is called after each run.
///
/// # Errors
/// The errors of [`run_case`] (with the run label in the message; a cycle
/// run that stops early stops the comparison, its partial outputs written)
/// and [`Error::Write`].
pub fn compare(
    case: &Case,
    file: &Path,
    axes: &[AxisValues],
    dir: &Path,
    mut progress: impl FnMut(&RunRecord),
) -> Result<Comparison, Error> {
    let start = std::time::Instant::now();
    let mut runs = Vec::new();
    let mut leaves = Vec::new();
    for variant in variants(case, axes) {
        let context = format!(" (compare run {})", variant.label);
        let run_dir = dir.join(&variant.label);
        // The run's own outputs, as `bigend run` writes them (with its plots).
        let outputs = Outputs {
            plots: true,
            vtk: false,
        };
        let ran = run_case(&variant.case, file, &run_dir, outputs, &context)?;
        if let Some(stopped) = ran.stopped {
            return Err(stopped);
        }
        let summary = ran.summary;
        let all = numeric_leaves(&summary).map_err(|e| Error::Write {
            path: run_dir.join("summary.json"),
            source: e.into(),
        })?;
        let iterations = COST_KEYS
            .iter()
            .filter(|(k, _)| *k != "wall_time_s")
            .filter_map(|(k, _)| {
                all.iter()
                    .find(|(name, _)| name == k)
                    .and_then(|(_, v)| *v)
                    .map(|n| (*k, n as u64))
            })
            .collect();
        let run = RunRecord {
            summary_file: format!("{}/summary.json", variant.label),
            label: variant.label,
            values: variant.values,
            wall_time_s: summary["wall_time_s"].as_f64().unwrap_or(f64::NAN),
            iterations,
            summary,
        };
        progress(&run);
        runs.push(run);
        leaves.push(all);
    }
    Ok(Comparison {
        case: case.name.clone(),
        case_file: file.display().to_string(),
        axes: axes
            .iter()
            .map(|a| AxisRecord {
                name: a.axis.name(),
                case_key: a.axis.case_key(),
                values: a.values.iter().map(|v| v.name()).collect(),
            })
            .collect(),
        baseline: runs.first().map(|r| r.label.clone()).unwrap_or_default(),
        quantities: quantities(&runs, &leaves),
        runs,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// The compared quantities: every non-cost leaf of any run (baseline order
/// first, then leaves only later runs have), with their differences.
fn quantities(runs: &[RunRecord], leaves: &[Vec<(String, Option<f64>)>]) -> Vec<Quantity> {
    let mut names: Vec<&str> = Vec::new();
    for run in leaves {
        for (name, _) in run {
            if !is_cost(name) && !names.contains(&name.as_str()) {
                names.push(name);
            }
        }
    }
    let value = |run: &[(String, Option<f64>)], name: &str| {
        run.iter().find(|(n, _)| n == name).and_then(|(_, v)| *v)
    };
    names
        .into_iter()
        .map(|name| {
            let values: Vec<_> = leaves.iter().map(|run| value(run, name)).collect();
            let base = values.first().copied().flatten();
            let differences = runs
                .iter()
                .zip(&values)
                .skip(1)
                .map(|(run, &x)| {
                    let (abs, rel) = difference(base, x);
                    Difference {
                        label: run.label.clone(),
                        abs,
                        rel,
                    }
                })
                .collect();
            Quantity {
                name: name.to_owned(),
                values,
                differences,
            }
        })
        .collect()
}

/// The side-by-side table of `bigend compare`: a header, one row per
/// quantity (a column per run, then the absolute and relative difference of
/// each non-baseline run to the baseline), then the cost block (wall time and
/// iteration counts per run).
pub fn table(c: &Comparison) -> String {
    const NAME_W: usize = 28;
    const DIFF_W: usize = 10;
    let mut t = String::new();
    let mut line = |s: String| {
        let _ = writeln!(t, "{}", s.trim_end());
    };
    let axes = c
        .axes
        .iter()
        .map(|a| format!("{} {}", a.name, a.values.join(",")))
        .collect::<Vec<_>>()
        .join("; ");
    line(format!(
        "{} (compare: {axes}; {} runs, baseline {})",
        c.case,
        c.runs.len(),
        c.baseline
    ));
    // A column per run, then an (abs, rel) pair per non-baseline run headed
    // "<label> - base"; each as wide as its header needs.
    let value_w: Vec<usize> = c.runs.iter().map(|r| r.label.len().max(13)).collect();
    let pairs: Vec<(String, usize)> = c
        .runs
        .iter()
        .skip(1)
        .map(|r| {
            let over = format!("{} - base", r.label);
            let abs_w = DIFF_W.max(over.len().saturating_sub(DIFF_W + 2));
            (over, abs_w)
        })
        .collect();
    let mut h1 = format!("  {:<NAME_W$}", "");
    let mut h2 = format!("  {:<NAME_W$}", "quantity");
    for (i, (r, w)) in c.runs.iter().zip(&value_w).enumerate() {
        h1.push_str(&format!("  {:>w$}", r.label));
        h2.push_str(&format!("  {:>w$}", if i == 0 { "(baseline)" } else { "" }));
    }
    for (over, abs_w) in &pairs {
        let pair_w = abs_w + 2 + DIFF_W;
        h1.push_str(&format!("  {over:>pair_w$}"));
        h2.push_str(&format!("  {:>abs_w$}  {:>DIFF_W$}", "abs", "rel"));
    }
    line(h1);
    line(h2);
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or_else(|| "-".to_owned(), f);
    for q in &c.quantities {
        let mut row = format!("  {:<NAME_W$}", q.name);
        for (v, w) in q.values.iter().zip(&value_w) {
            row.push_str(&format!("  {:>w$}", opt(*v, &fmt_value)));
        }
        for (d, (_, abs_w)) in q.differences.iter().zip(&pairs) {
            row.push_str(&format!(
                "  {:>abs_w$}  {:>DIFF_W$}",
                opt(d.abs, &|x| fmt_diff(x, 3)),
                opt(d.rel, &|x| fmt_diff(x, 2))
            ));
        }
        line(row);
    }
    line(String::new());
    let mut h = format!("  {:<NAME_W$}", "cost");
    for (r, w) in c.runs.iter().zip(&value_w) {
        h.push_str(&format!("  {:>w$}", r.label));
    }
    line(h);
    for (key, label) in COST_KEYS {
        let cells: Vec<Option<String>> = c
            .runs
            .iter()
            .map(|r| {
                if key == "wall_time_s" {
                    Some(format!("{:.3}", r.wall_time_s))
                } else {
                    r.iterations
                        .iter()
                        .find(|(k, _)| *k == key)
                        .map(|(_, n)| n.to_string())
                }
            })
            .collect();
        if cells.iter().all(Option::is_none) {
            continue;
        }
        let mut row = format!("  {label:<NAME_W$}");
        for (cell, w) in cells.into_iter().zip(&value_w) {
            row.push_str(&format!("  {:>w$}", cell.unwrap_or_else(|| "-".to_owned())));
        }
        line(row);
    }
    t
}

/// A table value: integers as such, others with seven significant digits.
fn fmt_value(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e9 {
        format!("{x:.0}")
    } else {
        sci(x, 6, false)
    }
}

/// A difference: `0` when exactly zero, else signed with `digits` decimals.
fn fmt_diff(x: f64, digits: usize) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        sci(x, digits, true)
    }
}

/// `x` in exponent notation with `digits` decimals and a signed two-digit
/// exponent (`1.234e-05`), with a leading `+` if `plus`.
fn sci(x: f64, digits: usize, plus: bool) -> String {
    let s = if plus {
        format!("{x:+.digits$e}")
    } else {
        format!("{x:.digits$e}")
    };
    two_digit_exponent(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::tests::BASE;

    fn base() -> Case {
        Case::from_toml(BASE).unwrap()
    }

    /// The labels of `variants`.
    fn labels(variants: &[Variant]) -> Vec<&str> {
        variants.iter().map(|v| v.label.as_str()).collect()
    }

    #[test]
    fn axis_values_parse_like_case_files() {
        let a = AxisValues::parse(Axis::Cavitation, "p-theta, complementarity").unwrap();
        assert_eq!(
            a.values,
            [
                AxisValue::Cavitation(Cavitation::PTheta),
                AxisValue::Cavitation(Cavitation::Complementarity)
            ]
        );
        let e = AxisValues::parse(Axis::Cavitation, "p-theta,foo").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--cavitation: unknown formulation \"foo\" (known: complementarity, p-theta)"
        );
        let e = AxisValues::parse(Axis::Couette, "upwind,upwind").unwrap_err();
        assert_eq!(e.to_string(), "--couette: \"upwind\" is given twice");
        let e = AxisValues::parse(Axis::Couette, "centred,").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--couette: unknown scheme \"\" (known: centred, upwind)"
        );
        // The same messages as the case file (not the elastic axis: its
        // values, rigid or the case's own, are not `elastic.model` names).
        for axis in Axis::ALL.into_iter().filter(|&a| a != Axis::Elastic) {
            let key = axis.case_key();
            let (table, name) = key.split_once('.').unwrap();
            let text = if table == "model" {
                let line = format!("{name} = \"zz\"");
                let own = "cavitation = \"complementarity\"";
                let to = if name == "cavitation" {
                    line
                } else {
                    format!("{own}\n{line}")
                };
                BASE.replace(own, &to)
            } else {
                format!("{BASE}[{table}]\n{name} = \"zz\"\n")
            };
            let issue = Case::from_toml(&text).unwrap_err();
            assert_eq!(issue.key, key);
            assert_eq!(Some(issue.message), axis.parse("zz").err());
        }
    }

    #[test]
    fn axis_values_round_trip() {
        for axis in Axis::ALL {
            let v = axis.value_of(&base());
            assert_eq!(v.axis(), axis);
            assert_eq!(axis.parse(v.name()), Ok(v));
            for name in axis.known_names() {
                assert_eq!(axis.parse(name).map(AxisValue::name), Ok(name));
            }
        }
    }

    /// Every axis has its row in the `compare` section of `docs/cases.md`.
    #[test]
    fn every_axis_is_documented() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/cases.md");
        let docs = std::fs::read_to_string(path).unwrap();
        for axis in Axis::ALL {
            let names = axis
                .known_names()
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let row = format!(
                "| `--{} NAMES` | `{}` | {names} |",
                axis.name(),
                axis.case_key()
            );
            assert!(docs.contains(&row), "docs/cases.md lacks {row}");
        }
    }

    #[test]
    fn cartesian_product() {
        let axes = [
            AxisValues::parse(Axis::Cavitation, "p-theta,complementarity").unwrap(),
            AxisValues::parse(Axis::Couette, "centred,upwind").unwrap(),
        ];
        let v = variants(&base(), &axes);
        assert_eq!(
            labels(&v),
            [
                "p-theta+centred",
                "p-theta+upwind",
                "complementarity+centred",
                "complementarity+upwind"
            ]
        );
        assert_eq!(v[1].case.cavitation, Cavitation::PTheta);
        assert_eq!(v[1].case.solver.couette, CouetteScheme::Upwind);
        assert_eq!(v[2].case.cavitation, Cavitation::Complementarity);
        assert_eq!(v[2].case.solver.couette, CouetteScheme::Centred);
        // An axis not given keeps the case's value and is not in the label.
        let v = variants(&base(), &axes[1..]);
        assert_eq!(labels(&v), ["centred", "upwind"]);
        assert!(
            v.iter()
                .all(|v| v.case.cavitation == Cavitation::Complementarity)
        );
        assert_eq!(
            v[1].values,
            [
                AxisValue::Cavitation(Cavitation::Complementarity),
                AxisValue::Couette(CouetteScheme::Upwind),
                AxisValue::Asperity(Asperity::None),
                AxisValue::FlowFactors(FlowFactorModel::None),
                AxisValue::Linear(Linear::Auto),
                AxisValue::Elastic(ElasticChoice::Rigid),
            ]
        );
        assert_eq!(variants(&base(), &[])[0].case, base());
    }

    #[test]
    fn asperity_axis() {
        let axes = [
            AxisValues::parse(Axis::Couette, "upwind").unwrap(),
            AxisValues::parse(Axis::Asperity, "none,greenwood-tripp,linear").unwrap(),
        ];
        assert_eq!(
            surface_plugins(&axes),
            [Asperity::None, Asperity::GreenwoodTripp, Asperity::Linear].map(Plugin::Asperity)
        );
        let v = variants(&base(), &axes);
        assert_eq!(
            labels(&v),
            ["upwind+none", "upwind+greenwood-tripp", "upwind+linear"]
        );
        assert_eq!(v[2].case.asperity, Asperity::Linear);
        assert_eq!(v[2].values[2], AxisValue::Asperity(Asperity::Linear));
        let e = AxisValues::parse(Axis::Asperity, "linear,gt").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--asperity: unknown asperity model \"gt\" (known: none, greenwood-tripp, linear)"
        );
        // The base case has no [surface] data: a run with contact is refused.
        let e = crate::solve::solve_steady(&v[1].case, v[1].case.grid).unwrap_err();
        assert!(
            matches!(e, crate::solve::SolveError::MissingSurface(_)),
            "{e}"
        );
    }

    #[test]
    fn flow_factors_axis() {
        let axes = [
            AxisValues::parse(Axis::Asperity, "none").unwrap(),
            AxisValues::parse(Axis::FlowFactors, "patir-cheng,none").unwrap(),
        ];
        assert_eq!(
            surface_plugins(&axes),
            [
                Plugin::Asperity(Asperity::None),
                Plugin::FlowFactors(FlowFactorModel::PatirCheng),
                Plugin::FlowFactors(FlowFactorModel::None),
            ]
        );
        let v = variants(&base(), &axes);
        assert_eq!(labels(&v), ["none+patir-cheng", "none+none"]);
        assert_eq!(v[0].case.flow_factors, FlowFactorModel::PatirCheng);
        assert_eq!(
            v[0].values[3],
            AxisValue::FlowFactors(FlowFactorModel::PatirCheng)
        );
        let e = AxisValues::parse(Axis::FlowFactors, "none,average").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--flow-factors: unknown flow-factor model \"average\" (known: none, patir-cheng)"
        );
        // The base case has no roughness: a patir-cheng run is refused.
        let e = crate::solve::solve_steady(&v[0].case, v[0].case.grid).unwrap_err();
        assert_eq!(
            e.to_string(),
            "flow-factor model \"patir-cheng\" has no [surface] data in this case"
        );
    }

    /// The plug-in axes run the options the case file's messages name
    /// (`compare run --flow-factors patir-cheng`).
    #[test]
    fn plugin_options_are_axis_options() {
        for p in Plugin::ALL {
            let axis = Axis::ALL
                .into_iter()
                .find(|a| a.case_key() == p.case_key())
                .unwrap_or_else(|| panic!("no axis for {}", p.case_key()));
            assert_eq!(p.option(), format!("--{}", axis.name()));
            assert_eq!(axis.parse(p.name()).map(AxisValue::name), Ok(p.name()));
        }
    }

    #[test]
    fn number_format() {
        assert_eq!(fmt_value(876.40654), "8.764065e+02");
        assert_eq!(fmt_value(-1.25e-5), "-1.250000e-05");
        assert_eq!(fmt_value(96.0), "96");
        assert_eq!(fmt_diff(0.0, 3), "0");
        assert_eq!(fmt_diff(-1.5e-9, 3), "-1.500e-09");
        assert_eq!(fmt_diff(2.0e12, 2), "+2.00e+12");
        assert_eq!(sci(f64::NAN, 2, false), "NaN");
    }

    #[test]
    fn differences() {
        assert_eq!(difference(Some(2.0), Some(3.0)), (Some(1.0), Some(0.5)));
        assert_eq!(difference(Some(-2.0), Some(-3.0)), (Some(-1.0), Some(-0.5)));
        assert_eq!(difference(Some(0.0), Some(0.0)), (Some(0.0), Some(0.0)));
        assert_eq!(difference(Some(0.0), Some(1.0)), (Some(1.0), None));
        assert_eq!(difference(None, Some(1.0)), (None, None));
    }

    #[test]
    fn leaves_are_named_by_path() {
        #[derive(Serialize)]
        struct Inner {
            d: u32,
        }
        #[derive(Serialize)]
        struct Outer {
            z: i32,
            b: [Option<f64>; 2],
            c: Inner,
            s: &'static str,
            a: bool,
        }
        let v = Outer {
            z: -1,
            b: [Some(2.5), None],
            c: Inner { d: 3 },
            s: "x",
            a: true,
        };
        let l = numeric_leaves(&v).unwrap();
        let names: Vec<_> = l.iter().map(|(n, _)| n.as_str()).collect();
        // Field order, not alphabetical.
        assert_eq!(names, ["z", "b[0]", "b[1]", "c.d"]);
        assert_eq!(l[0].1, Some(-1.0));
        assert_eq!(l[1].1, Some(2.5));
        assert_eq!(l[2].1, None);
    }

    /// Every cost key is a key of a prescribed-load summary (with a
    /// compliance, for the elastic passes), so renaming a summary field
    /// cannot silently drop it from the cost block.
    #[test]
    fn cost_keys_are_summary_keys() {
        let text = BASE
            .replace("circumferential = 120", "circumferential = 16")
            .replace("axial = 40", "axial = 5")
            .replace("eccentricity_ratio = 0.6", "load_n = [500.0, 0.0]")
            + "[elastic]\nmodel = \"winkler\"\nliner_thickness = 1e-3\nliner_modulus = 1e9\n";
        let case = Case::from_toml(&text).unwrap();
        let outcome = crate::solve::solve_steady(&case, case.grid).unwrap();
        let summary = crate::report::Summary::new(&case, Path::new("c.toml"), &outcome);
        let leaves = numeric_leaves(&summary).unwrap();
        // The cycle summary's keys, from an (empty) outcome.
        let cycle = crate::cycle::CycleOutcome {
            grid: case.grid,
            cavitation: case.cavitation,
            linear: None,
            asperity: case.asperity,
            flow_factors: case.flow_factors,
            clearance: 1e-5,
            rows: Vec::new(),
            damage: Vec::new(),
            snapshots: crate::cycle::Snapshots::default(),
            frames: Vec::new(),
            maps: crate::cycle::PressureMaps {
                theta_deg: Vec::new(),
                z_m: Vec::new(),
                film: Vec::new(),
                asperity: Vec::new(),
            },
            cycles_run: 1,
            periodicity_error: f64::INFINITY,
            periodic: false,
            wear_updates: 0,
            total_newton_iterations: 1,
            total_factorizations: 1,
            total_krylov_iterations: 1,
            total_film_solves: 1,
            step_halvings: 0,
            elastic: "rigid",
            elastic_modes: 0,
            total_elastic_iterations: 0,
            wall_time: core::time::Duration::ZERO,
            ending: crate::cycle::Ending::Complete,
        };
        let cycle_summary =
            crate::cycle_report::CycleSummary::new(&case, Path::new("c.toml"), &cycle);
        let cycle_leaves = numeric_leaves(&cycle_summary).unwrap();
        for (key, _) in COST_KEYS {
            let has = |leaves: &[(String, Option<f64>)]| {
                leaves.iter().any(|(k, v)| k == key && v.is_some())
            };
            assert!(
                has(&leaves) || has(&cycle_leaves),
                "neither summary has a number {key}"
            );
        }
    }
}
