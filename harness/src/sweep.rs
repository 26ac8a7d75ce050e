//! Parameter sweeps: `bigend sweep CASE.toml --set key=v1,v2,… [--set …]`.
//!
//! The sweep is the Cartesian product of the `--set` values (the first key
//! slowest). Point `k` (1-based) is the case file with the point's keys set
//! (a dotted key path into the TOML: `engine.speed_rpm`, `grid.axial`; a
//! value reads as a boolean, an integer, a float or else a string), run as
//! `bigend run` would into `DIR/point-KKK/`, on `--jobs` threads (rayon).
//! `DIR/sweep.csv` has one row per point: `point`, the swept keys, and the
//! numeric leaves of its `summary.json` (the wall time left out, so that
//! the file is the same for any `--jobs`; numbers in Rust's shortest
//! round-trip form). `DIR/plots/` has each figure against the first swept
//! key when its values are numbers.
//!
//! `--shard i/n` runs only the i-th of n contiguous slices of the points
//! (their numbers unchanged), for a Slurm job array; `bigend sweep --merge
//! DIR…` joins the shards' `sweep.csv` into one, rows in point order, which
//! equals the unsharded sweep's.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::case::{Case, CaseIssue};
use crate::compare::numeric_leaves;
use crate::error::Error;
use crate::run::{Outputs, run_case};

/// One `--set key=v1,v2,…`.
#[derive(Debug, Clone, PartialEq)]
pub struct SetArg {
    /// Dotted key path.
    pub key: String,
    /// The values as written.
    pub values: Vec<String>,
}

impl SetArg {
    /// Parses `key=v1,v2,…`.
    ///
    /// # Errors
    /// A message for a missing `=`, an empty key or an empty value.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (key, values) = text
            .split_once('=')
            .ok_or_else(|| format!("--set {text:?}: write key=v1,v2,…"))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(format!("--set {text:?}: the key is not a dotted key path"));
        }
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_owned()).collect();
        if values.iter().any(String::is_empty) {
            return Err(format!("--set {text:?}: an empty value"));
        }
        Ok(Self {
            key: key.to_owned(),
            values,
        })
    }
}

/// `--shard i/n`: the i-th (1-based) of n slices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1…count.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// Parses `i/n` with `1 ≤ i ≤ n`.
    ///
    /// # Errors
    /// A message naming the problem.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--shard {text:?}: write i/n with 1 ≤ i ≤ n");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// The point numbers (1-based) of this slice of `points` points.
    fn range(self, points: usize) -> core::ops::Range<usize> {
        let per = points.div_ceil(self.count);
        let start = ((self.index - 1) * per).min(points);
        (start + 1)..((start + per).min(points) + 1)
    }
}

/// A value of `--set` as TOML: a boolean, an integer, a float, or a string.
fn toml_value(text: &str) -> toml::Value {
    if let Ok(b) = text.parse::<bool>() {
        toml::Value::Boolean(b)
    } else if let Ok(i) = text.parse::<i64>() {
        toml::Value::Integer(i)
    } else if let Ok(f) = text.parse::<f64>() {
        toml::Value::Float(f)
    } else {
        toml::Value::String(text.trim_matches('"').to_owned())
    }
}

/// `text` with the dotted `key` set to `value`.
fn with_key(text: &str, key: &str, value: &str) -> Result<String, String> {
    let mut doc: toml::Table = text.parse().map_err(|e| format!("{e}"))?;
    let parts: Vec<&str> = key.split('.').collect();
    let (leaf, tables) = parts.split_last().ok_or_else(|| "empty key".to_owned())?;
    let mut table = &mut doc;
    for (depth, part) in tables.iter().enumerate() {
        let entry = table
            .entry((*part).to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry
            .as_table_mut()
            .ok_or_else(|| format!("{} is not a table", parts[..=depth].join(".")))?;
    }
    table.insert((*leaf).to_owned(), toml_value(value));
    toml::to_string(&doc).map_err(|e| e.to_string())
}

/// One point of the sweep: its number and its key values.
#[derive(Debug, Clone)]
struct Point {
    number: usize,
    values: Vec<(String, String)>,
}

/// The Cartesian product of `sets`, first key slowest.
fn points(sets: &[SetArg]) -> Vec<Point> {
    let mut all: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for set in sets {
        all = all
            .into_iter()
            .flat_map(|prefix| {
                set.values.iter().map(move |v| {
                    let mut p = prefix.clone();
                    p.push((set.key.clone(), v.clone()));
                    p
                })
            })
            .collect();
    }
    all.into_iter()
        .enumerate()
        .map(|(k, values)| Point {
            number: k + 1,
            values,
        })
        .collect()
}

/// A finished sweep.
#[derive(Debug, Clone)]
pub struct SweepResult {
    /// `sweep.csv`.
    pub csv: PathBuf,
    /// The figure plots.
    pub plots: Vec<PathBuf>,
    /// Per point run: number, label, wall time (s).
    pub runs: Vec<(usize, String, f64)>,
}

/// Runs the sweep of `file` over `sets` (the `shard` slice of it) on
/// `jobs` threads into `dir`; `plots`: the runs' own plots too.
///
/// # Errors
/// [`Error::Invalid`] naming the case file, the point and the key for a
/// point whose case is invalid; a run's error; [`Error::Write`].
pub fn sweep(
    file: &Path,
    sets: &[SetArg],
    shard: Option<Shard>,
    jobs: usize,
    dir: &Path,
    plots: bool,
) -> Result<SweepResult, Error> {
    let text = crate::input::read_text(file, crate::input::CASE_FILE_LIMIT).map_err(|source| {
        Error::Read {
            file: file.to_path_buf(),
            source,
        }
    })?;
    let case_dir = file.parent().unwrap_or_else(|| Path::new(""));
    let all = points(sets);
    let range = shard.map_or(1..all.len() + 1, |s| s.range(all.len()));
    let mine: Vec<&Point> = all.iter().filter(|p| range.contains(&p.number)).collect();
    // Every point's case first: a bad value fails before anything runs.
    let cases = mine
        .iter()
        .map(|p| {
            let label = label(p);
            let mut t = text.clone();
            for (key, value) in &p.values {
                t = with_key(&t, key, value)
                    .map_err(|message| Error::invalid(file, CaseIssue::new(key, message)))?;
            }
            Case::from_toml_in(&t, case_dir)
                .map(|case| (case, label))
                .map_err(|issue| {
                    Error::invalid(
                        file,
                        CaseIssue::new(
                            issue.key,
                            format!("{} (sweep point {})", issue.message, p.number),
                        ),
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::Write {
            path: dir.to_path_buf(),
            source: std::io::Error::other(e.to_string()),
        })?;
    let outputs = Outputs { plots, vtk: false };
    let results: Vec<Result<PointRun, Error>> = pool.install(|| {
        mine.par_iter()
            .zip(cases.par_iter())
            .map(|(p, (case, label))| {
                let point_dir = dir.join(format!("point-{:03}", p.number));
                let context = format!(" (sweep point {})", p.number);
                let ran = run_case(case, file, &point_dir, outputs, &context)?;
                let wall = ran.summary["wall_time_s"].as_f64().unwrap_or(f64::NAN);
                Ok((p.number, label.clone(), wall, ran.summary, ran.stopped))
            })
            .collect()
    });
    let mut results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    // The swept keys, then the run's status (`ok`, `failed`, `interrupted`).
    let keys: Vec<&str> = sets
        .iter()
        .map(|s| s.key.as_str())
        .chain(["status"])
        .collect();
    let mut points = Vec::with_capacity(results.len());
    for ((number, _, _, summary, _), p) in results.iter().zip(&mine) {
        let leaves = numeric_leaves(summary).map_err(|e| Error::Write {
            path: dir.join("sweep.csv"),
            source: e.into(),
        })?;
        let status = summary["status"].as_str().unwrap_or_default().to_owned();
        let values = p
            .values
            .iter()
            .map(|(_, v)| v.clone())
            .chain([status])
            .collect();
        points.push((*number, values, leaves));
    }
    let (header, rows) = figure_table(&keys, points);
    crate::report::create_dir(dir)?;
    let csv = dir.join("sweep.csv");
    write_rows(&csv, &header, &rows)?;
    let plots = crate::plots::write_sweep_plots(&dir.join("plots"), &header, &rows, keys.len())?;
    // A point that stopped early fails the sweep, after the table of all points is written.
    if let Some(stopped) = results.iter_mut().find_map(|r| r.4.take()) {
        return Err(stopped);
    }
    Ok(SweepResult {
        csv,
        plots,
        runs: results
            .into_iter()
            .map(|(n, l, w, _, _)| (n, l, w))
            .collect(),
    })
}

/// One point's run: its number, label, wall time (s), `summary.json`, and
/// why it stopped early.
type PointRun = (usize, String, f64, serde_json::Value, Option<Error>);

/// One point's row before formatting: its number, swept values as written,
/// and the numeric leaves of its summary.
type PointFigures = (usize, Vec<String>, Vec<(String, Option<f64>)>);

/// The table of a sweep: per point its number, swept values and summary
/// leaves. The figure columns are the union of the points' leaves (the wall
/// time left out), in the order first seen, so that a figure one point lacks
/// (a peak without contact) leaves its cell empty instead of shifting the row.
fn figure_table(keys: &[&str], points: Vec<PointFigures>) -> (Vec<String>, Vec<Vec<String>>) {
    let mut columns: Vec<String> = Vec::new();
    for (_, _, leaves) in &points {
        for (k, _) in leaves {
            if k != "wall_time_s" && !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    let header = core::iter::once("point".to_owned())
        .chain(keys.iter().map(|k| (*k).to_owned()))
        .chain(columns.iter().cloned())
        .collect();
    let rows = points
        .into_iter()
        .map(|(number, values, leaves)| {
            let mut row = vec![number.to_string()];
            row.extend(values);
            row.extend(columns.iter().map(|c| {
                leaves
                    .iter()
                    .find(|(k, _)| k == c)
                    .and_then(|(_, v)| *v)
                    .map_or(String::new(), |x| x.to_string())
            }));
            row
        })
        .collect();
    (header, rows)
}

/// The label of a point: its key values.
fn label(p: &Point) -> String {
    p.values
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Writes a CSV of `header` and `rows`.
fn write_rows(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<(), Error> {
    crate::cycle_report::write_csv(path, |w| {
        w.write_record(header)?;
        for row in rows {
            w.write_record(row)?;
        }
        Ok(())
    })
}

/// Joins the `sweep.csv` of the shard folders `dirs` into `out/sweep.csv`.
///
/// # Errors
/// [`Error::Read`] for a missing file, [`Error::Merge`] for shards of
/// different sweeps (headers) or a point in two shards.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<PathBuf, Error> {
    let mut header: Option<Vec<String>> = None;
    let mut rows: Vec<Vec<String>> = Vec::new();
    for dir in dirs {
        let path = dir.join("sweep.csv");
        let text =
            crate::input::read_text(&path, crate::input::DATA_FILE_LIMIT).map_err(|source| {
                Error::Read {
                    file: path.clone(),
                    source,
                }
            })?;
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let h: Vec<String> = reader
            .headers()
            .map_err(|e| Error::Merge {
                file: path.clone(),
                message: e.to_string(),
            })?
            .iter()
            .map(str::to_owned)
            .collect();
        match &header {
            Some(old) if *old != h => {
                return Err(Error::Merge {
                    file: path,
                    message: "its columns differ from the first shard's: not the same sweep".into(),
                });
            }
            _ => header = Some(h),
        }
        for record in reader.records() {
            let record = record.map_err(|e| Error::Merge {
                file: path.clone(),
                message: e.to_string(),
            })?;
            rows.push(record.iter().map(str::to_owned).collect());
        }
    }
    let number = |r: &Vec<String>| r.first().and_then(|n| n.parse::<usize>().ok()).unwrap_or(0);
    rows.sort_by_key(number);
    if let Some(w) = rows.windows(2).find(|w| number(&w[0]) == number(&w[1])) {
        return Err(Error::Merge {
            file: out.to_path_buf(),
            message: format!("point {} is in two shards", number(&w[0])),
        });
    }
    crate::report::create_dir(out)?;
    let csv = out.join("sweep.csv");
    write_rows(&csv, &header.unwrap_or_default(), &rows)?;
    Ok(csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_shards_and_keys() {
        let s = SetArg::parse("engine.speed_rpm=8500, 10500").unwrap();
        assert_eq!(s.values, ["8500", "10500"]);
        assert!(SetArg::parse("speed").is_err());
        assert!(SetArg::parse("a..b=1").is_err());
        assert!(SetArg::parse("a=1,,2").is_err());
        assert_eq!(Shard::parse("2/3").unwrap().range(7), 4..7);
        assert_eq!(Shard::parse("3/3").unwrap().range(7), 7..8);
        assert_eq!(Shard::parse("3/3").unwrap().range(2), 3..3);
        assert!(Shard::parse("0/2").is_err() && Shard::parse("3/2").is_err());
        let p = points(&[
            SetArg::parse("a=1,2").unwrap(),
            SetArg::parse("b.c=x,y,z").unwrap(),
        ]);
        assert_eq!(p.len(), 6);
        assert_eq!(label(&p[4]), "a=2 b.c=y");
        let t = with_key("[engine]\nspeed_rpm = 1.0\n", "engine.speed_rpm", "8500").unwrap();
        assert!(t.contains("speed_rpm = 8500"), "{t}");
        assert!(with_key("[engine]\nx = 1\n", "engine.x.y", "2").is_err());
    }

    #[test]
    fn a_figure_one_point_lacks_leaves_an_empty_cell() {
        let leaf = |k: &str, v: f64| (k.to_owned(), Some(v));
        let (header, rows) = figure_table(
            &["a"],
            vec![
                (
                    1,
                    vec!["1".into()],
                    vec![leaf("x", 1.5), leaf("wall_time_s", 9.0), leaf("z", 3.0)],
                ),
                (
                    2,
                    vec!["2".into()],
                    vec![leaf("x", 2.5), leaf("y", 7.0), leaf("z", 4.0)],
                ),
            ],
        );
        assert_eq!(header, ["point", "a", "x", "z", "y"]);
        assert_eq!(rows[0], ["1", "1", "1.5", "3", ""]);
        assert_eq!(rows[1], ["2", "2", "2.5", "4", "7"]);
    }
}
