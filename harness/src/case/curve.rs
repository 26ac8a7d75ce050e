//! Curves over the engine cycle read from CSV files (cylinder pressure, load
//! diagram): validation and periodic linear interpolation over 720°.
//!
//! ## Cycle coverage
//!
//! The crank angles must increase strictly. Their span `last − first` must be
//! at most 720° and at least 720° minus the largest sample spacing, so that
//! the wrap-around interval from the last sample to `first + 720°`, which
//! closes the loop, is no longer than the longest interval inside the table.
//! If `last = first + 720°` (to 1e-9 relative) the last row repeats the first
//! and its values must agree with it (to 1e-9 of the column's largest
//! magnitude); it is then dropped.

use core::fmt;
use std::path::Path;

use super::issue::fmt_number;
use crate::csv_line::line_of;

/// Length of the four-stroke cycle, degrees of crank angle.
pub const CYCLE_DEG: f64 = 720.0;

/// Relative tolerance of the cycle closure (`last = first + 720°`) and of the
/// agreement of a repeated first row.
const CLOSURE_TOLERANCE: f64 = 1e-9;

/// A validated periodic curve of `N` columns over one 720° cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleCurve<const N: usize> {
    /// Crank angles, degrees, strictly increasing, spanning less than 720°.
    angles_deg: Vec<f64>,
    /// The values at each angle.
    values: Vec<[f64; N]>,
}

/// A problem with a CSV table: the line (1-based, the header is line 1) and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CurveIssue {
    /// Line of the CSV file, if the problem has one.
    pub line: Option<u64>,
    /// What is wrong, one line.
    pub message: String,
}

impl CurveIssue {
    fn at(line: u64, message: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            message: message.into(),
        }
    }

    fn whole(message: impl Into<String>) -> Self {
        Self {
            line: None,
            message: message.into(),
        }
    }

    /// The issue as the message of a case key: `<file>[ line L]: <what>`.
    pub fn in_file(&self, file: &Path) -> String {
        match self.line {
            Some(l) => format!("{} line {l}: {}", file.display(), self.message),
            None => format!("{}: {}", file.display(), self.message),
        }
    }
}

impl fmt::Display for CurveIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "line {l}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl<const N: usize> CycleCurve<N> {
    /// A curve from samples `(crank angle in degrees, values)`; `lines` are
    /// the source lines of the samples, for the messages.
    ///
    /// # Errors
    /// Fewer than two samples, non-finite values, angles not strictly
    /// increasing, or a table that does not cover one cycle (module docs).
    pub fn new(samples: Vec<(f64, [f64; N])>, lines: &[u64]) -> Result<Self, CurveIssue> {
        let line = |i: usize| lines.get(i).copied().unwrap_or(0);
        if samples.len() < 2 {
            return Err(CurveIssue::whole(format!(
                "needs at least two rows of data over the 720° cycle, got {}",
                samples.len()
            )));
        }
        for (i, (a, v)) in samples.iter().enumerate() {
            if !a.is_finite() || v.iter().any(|x| !x.is_finite()) {
                return Err(CurveIssue::at(
                    line(i),
                    "every value must be a finite number",
                ));
            }
        }
        let mut largest_spacing = 0.0f64;
        for (i, w) in samples.windows(2).enumerate() {
            let (a, b) = (w[0].0, w[1].0);
            if b <= a {
                return Err(CurveIssue::at(
                    line(i + 1),
                    format!(
                        "crank angles must increase ({} after {})",
                        fmt_number(b),
                        fmt_number(a)
                    ),
                ));
            }
            largest_spacing = largest_spacing.max(b - a);
        }
        let (first, last) = (samples[0], samples[samples.len() - 1]);
        let span = last.0 - first.0;
        let last_line = line(samples.len() - 1);
        let closes = (span - CYCLE_DEG).abs() <= CLOSURE_TOLERANCE * CYCLE_DEG;
        if span > CYCLE_DEG && !closes {
            return Err(CurveIssue::at(
                last_line,
                format!(
                    "the crank angles span {}° (from {} to {}), more than one 720° cycle",
                    fmt_number(span),
                    fmt_number(first.0),
                    fmt_number(last.0)
                ),
            ));
        }
        if !closes && CYCLE_DEG - span > largest_spacing {
            return Err(CurveIssue::whole(format!(
                "the crank angles span {}° (from {} to {}): they must cover the 720° cycle, \
                 leaving a wrap-around gap ({}°) no longer than the largest spacing ({}°)",
                fmt_number(span),
                fmt_number(first.0),
                fmt_number(last.0),
                fmt_number(CYCLE_DEG - span),
                fmt_number(largest_spacing)
            )));
        }
        let mut samples = samples;
        if closes {
            for j in 0..N {
                let scale = samples.iter().fold(0.0f64, |m, s| m.max(s.1[j].abs()));
                if (last.1[j] - first.1[j]).abs() > CLOSURE_TOLERANCE * scale {
                    return Err(CurveIssue::at(
                        last_line,
                        format!(
                            "the last row is the first one 720° later, so its values must agree \
                             with the first row's (column {}: {} vs {})",
                            j + 2,
                            fmt_number(last.1[j]),
                            fmt_number(first.1[j])
                        ),
                    ));
                }
            }
            samples.pop();
        }
        let (angles_deg, values) = samples.into_iter().unzip();
        Ok(Self { angles_deg, values })
    }

    /// The crank angles of the samples, degrees (without a repeated first
    /// row).
    pub fn angles_deg(&self) -> &[f64] {
        &self.angles_deg
    }

    /// The sampled values, one array per angle of [`CycleCurve::angles_deg`].
    pub fn values(&self) -> &[[f64; N]] {
        &self.values
    }

    /// The curve at crank angle `crank_deg` (any angle; wrapped into the
    /// cycle), by linear interpolation between the neighbouring samples and,
    /// past the last sample, towards the first one 720° later. Not finite
    /// for a non-finite angle.
    pub fn at(&self, crank_deg: f64) -> [f64; N] {
        let first = self.angles_deg[0];
        let t = first + (crank_deg - first).rem_euclid(CYCLE_DEG);
        // Index of the first sample after t (≥ 1: t ≥ first).
        let hi = self.angles_deg.partition_point(|&a| a <= t);
        let lo = hi.saturating_sub(1);
        let (a0, v0) = (self.angles_deg[lo], self.values[lo]);
        let (a1, v1) = match self.angles_deg.get(hi) {
            Some(&a) => (a, self.values[hi]),
            None => (first + CYCLE_DEG, self.values[0]),
        };
        let s = (t - a0) / (a1 - a0);
        core::array::from_fn(|j| v0[j] + s * (v1[j] - v0[j]))
    }
}

/// The numbers of a CSV table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The rows, one number per column.
    pub rows: Vec<Vec<f64>>,
    /// The file line of each row (1-based).
    pub lines: Vec<u64>,
    /// Whether the optional last column is present.
    pub has_optional: bool,
}

/// Reads a CSV table with the header `columns` (and optionally, when
/// `optional` is given, one more column of that name).
///
/// Lines starting with `#` are comments; spaces around fields are ignored.
///
/// # Errors
/// A bad header, a row of the wrong length or a field that is not a number,
/// at its line.
pub fn read_table(
    text: &str,
    columns: &[&str],
    optional: Option<&str>,
) -> Result<Table, CurveIssue> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let expected = match optional {
        Some(o) => format!("{}[,{o}]", columns.join(",")),
        None => columns.join(","),
    };
    let header = match records.next() {
        None => {
            return Err(CurveIssue::whole(format!(
                "empty file (expected the header {expected})"
            )));
        }
        Some(r) => r.map_err(|e| csv_issue(text, &e))?,
    };
    let record_line = |r: &csv::StringRecord| r.position().map_or(0, |p| line_of(text, p));
    let header_line = record_line(&header);
    let names: Vec<&str> = header.iter().collect();
    let with_optional = matches!(optional,
        Some(o) if names.len() == columns.len() + 1 && names.last() == Some(&o));
    if names[..names.len().min(columns.len())] != *columns
        || !(names.len() == columns.len() || with_optional)
    {
        return Err(CurveIssue::at(
            header_line,
            format!("header must be {expected}, got {}", names.join(",")),
        ));
    }
    let width = names.len();
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    for record in records {
        let record = record.map_err(|e| csv_issue(text, &e))?;
        let line = record_line(&record);
        if record.len() != width {
            return Err(CurveIssue::at(
                line,
                format!(
                    "expected {width} fields ({}), got {}",
                    names.join(","),
                    record.len()
                ),
            ));
        }
        let row = record
            .iter()
            .zip(&names)
            .map(|(field, name)| {
                field
                    .parse::<f64>()
                    .map_err(|_| CurveIssue::at(line, format!("{name}: not a number: {field:?}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(row);
        lines.push(line);
    }
    Ok(Table {
        rows,
        lines,
        has_optional: with_optional,
    })
}

fn csv_issue(text: &str, e: &csv::Error) -> CurveIssue {
    match e.position() {
        Some(p) => CurveIssue::at(line_of(text, p), format!("invalid CSV: {e}")),
        None => CurveIssue::whole(format!("invalid CSV: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(rows: &[(f64, f64)]) -> Result<CycleCurve<1>, CurveIssue> {
        let lines: Vec<u64> = (2..).take(rows.len()).collect();
        CycleCurve::new(rows.iter().map(|&(a, v)| (a, [v])).collect(), &lines)
    }

    #[test]
    fn interpolation_is_exact_at_samples_and_linear_between() {
        // Exact arithmetic on small binary fractions: compared with ==, or
        // to 1e-12 where a division by the spacing rounds.
        let c = curve(&[(0.0, 1.0), (180.0, 3.0), (360.0, 7.0), (540.0, 3.0)]).unwrap();
        assert_eq!(c.at(0.0), [1.0]);
        assert_eq!(c.at(180.0), [3.0]);
        assert_eq!(c.at(360.0), [7.0]);
        assert_eq!(c.at(540.0), [3.0]);
        assert_eq!(c.at(90.0), [2.0]);
        assert!((c.at(300.0)[0] - (3.0 + 4.0 * 120.0 / 180.0)).abs() < 1e-12);
        // Wrap-around: from 540° (3) back to 720° ≡ 0° (1).
        assert_eq!(c.at(630.0), [2.0]);
        assert_eq!(c.at(720.0), [1.0]);
        assert_eq!(c.at(-90.0), [2.0]);
        assert_eq!(c.at(720.0 + 90.0), [2.0]);
        assert_eq!(c.at(-720.0 * 3.0 + 360.0), [7.0]);
    }

    #[test]
    fn any_start_angle_and_a_repeated_first_row() {
        // A table from −360° to 360° with the closing row repeated.
        let c = curve(&[(-360.0, 0.0), (0.0, 10.0), (360.0, 0.0)]).unwrap();
        assert_eq!(c.angles_deg(), &[-360.0, 0.0]);
        assert_eq!(c.at(360.0), [0.0]);
        assert_eq!(c.at(180.0), [5.0]);
        assert_eq!(c.at(540.0), [5.0]);
        assert_eq!(c.at(0.0), [10.0]);
    }

    #[test]
    fn coverage_and_order_are_checked() {
        let e = curve(&[(0.0, 1.0), (10.0, 1.0), (5.0, 1.0)]).unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("must increase"), "{e}");
        let e = curve(&[(0.0, 1.0), (180.0, 1.0), (360.0, 1.0)]).unwrap_err();
        assert!(e.message.contains("must cover the 720° cycle"), "{e}");
        let e = curve(&[(0.0, 1.0), (400.0, 1.0), (800.0, 1.0)]).unwrap_err();
        assert!(e.message.contains("more than one 720° cycle"), "{e}");
        let e = curve(&[(0.0, 1.0), (360.0, 1.0), (720.0, 2.0)]).unwrap_err();
        assert!(e.message.contains("must agree"), "{e}");
        assert_eq!(e.line, Some(4));
        let e = curve(&[(0.0, f64::NAN), (360.0, 1.0)]).unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        assert!(curve(&[(0.0, 1.0)]).is_err());
        // The wrap-around gap may equal the largest spacing.
        assert!(curve(&[(0.0, 1.0), (360.0, 1.0)]).is_ok());
    }

    #[test]
    fn tables() {
        let t = read_table("# note\na, b\n1, 2\n\n3,4\n", &["a", "b"], None).unwrap();
        assert_eq!(t.rows, vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert_eq!(t.lines, vec![3, 5]);
        assert!(!t.has_optional);
        let t = read_table("a,b,c\n1,2,3\n", &["a", "b"], Some("c")).unwrap();
        assert!(t.has_optional);
        let e = read_table("a,x\n1,2\n", &["a", "b"], None).unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("header must be a,b, got a,x"), "{e}");
        let e = read_table("a,b,c\n", &["a", "b"], None).unwrap_err();
        assert!(e.message.contains("header must be"), "{e}");
        let e = read_table("a,b\n1,2\n1\n", &["a", "b"], None).unwrap_err();
        assert_eq!(e.line, Some(3));
        let e = read_table("a,b\n1,zz\n", &["a", "b"], None).unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("b: not a number"), "{e}");
        assert!(read_table("", &["a"], None).is_err());
    }
}
