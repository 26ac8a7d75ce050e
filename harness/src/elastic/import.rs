//! FE compliance import: a Matrix Market file and a node CSV.
//!
//! **Matrix.** An `N × N` compliance `C_fe` (m/N) over FE surface nodes:
//! entry `C_ij` is the radial displacement of node `i` (positive opens the
//! gap) under a unit radial force on node `j`. The file is Matrix Market,
//! `%%MatrixMarket matrix {coordinate|array} {real|integer} {general|symmetric}`
//! (keywords in any case; a UTF-8 byte-order mark is skipped in all files);
//! symmetric files store the lower triangle (`i ≥ j`), array files store
//! values column by column; entries a coordinate file leaves out are zero,
//! an entry given twice is an error; `%` lines and blank lines are skipped.
//! Values are finite (Fortran `1.0D-9` is read as `1.0e-9`). The matrix is
//! checked symmetric to `|C_ij − C_ji| ≤ SYMMETRY_TOLERANCE · max |C|`
//! ([`SYMMETRY_TOLERANCE`] = 1e-8) and then symmetrised, `(C + Cᵀ)/2`;
//! semidefiniteness is checked by the eigendecomposition
//! ([`super::modal::ModalBasis::new`]).
//!
//! The reader is written here rather than taken from `nalgebra-sparse`'s
//! `io`: that reader panics on a dimension beyond `usize` (`parse().unwrap()`)
//! and its errors are multi-line and carry no line number for bad entries.
//!
//! **Nodes.** A CSV with header `node,theta_deg,z_m` and one line per matrix
//! row: `node` is the row number as in the Matrix Market file, 1-based
//! (`1…N`); a file that uses node `0` is read as 0-based (`0…N−1`). Every
//! row has exactly one node line (checked). Lines starting with `#` are
//! comments. Line numbers in messages are physical lines, 1-based.
//!
//! **On the film grid.** With `I` the interpolation operator of
//! [`super::mapping`] (film nodes × FE nodes), displacements interpolate,
//! `δ_film = I δ_fe`, and film nodal forces lump back onto the FE nodes by
//! the transpose, `f_fe = Iᵀ f_film` (the same virtual work), so
//!
//! ```text
//! C_film = I C_fe Iᵀ,
//! ```
//!
//! symmetric and positive semidefinite whenever `C_fe` is.
//!
//! **Inertia loads.** A CSV with header `crank_deg,node,force_n` gives, per
//! crank angle, radial nodal forces on the FE nodes (N, the sense of the
//! film forces: positive pushes the bore surface outwards; nodes numbered
//! as in the node file; nodes a crank angle leaves out carry no load), as
//! seed 000 adds the rod's distributed inertia. Each set gives the film
//! displacement `δ_inertia(φ_s) = I C_fe f(φ_s)`; in between, `δ_inertia` is
//! linear in φ, periodic over 720° ([`InertiaDisplacements::at_into`]).

use super::mapping::{Interpolation, MapError, SurfacePoint};
use crate::case::escape_controls;
use crate::csv_line::line_of;
use bigend_kernel::grid::Grid;
use std::path::Path;

/// Relative symmetry tolerance: `|C_ij − C_ji| ≤ SYMMETRY_TOLERANCE · max |C|`.
pub const SYMMETRY_TOLERANCE: f64 = 1e-8;

/// What is wrong with an elastic data file; its one-line message names the
/// file and, where it applies, the 1-based line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ElasticDataError {
    /// A problem on one line of a file.
    #[error("{file} line {line}: {message}")]
    Line {
        /// The file as given.
        file: String,
        /// 1-based line (the header is line 1).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A problem with a file as a whole.
    #[error("{file}: {message}")]
    File {
        /// The file as given.
        file: String,
        /// What is wrong.
        message: String,
    },
}

impl ElasticDataError {
    /// A problem on `line` of `file`.
    /// (Control characters in the file name or the message, which may quote
    /// the file, are escaped: the error stays one line.)
    pub(crate) fn line(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self::Line {
            file: escape_controls(file.to_owned()),
            line,
            message: escape_controls(message.into()),
        }
    }

    /// A problem with `file` as a whole.
    pub(crate) fn file(file: &str, message: impl Into<String>) -> Self {
        Self::File {
            file: escape_controls(file.to_owned()),
            message: escape_controls(message.into()),
        }
    }
}

/// A validated FE compliance: the symmetric `N × N` matrix (row-major, m/N)
/// and its `N` surface nodes in matrix-row order.
#[derive(Debug, Clone, PartialEq)]
pub struct FeCompliance {
    matrix_file: String,
    nodes_file: String,
    matrix: Vec<f64>,
    nodes: Vec<SurfacePoint>,
    node_lines: Vec<usize>,
    node_base: usize,
}

impl FeCompliance {
    /// Reads and checks the matrix file `matrix` and the node file `nodes`
    /// (module docs for the formats).
    ///
    /// # Errors
    /// [`ElasticDataError`] naming the file and line of the first problem.
    pub fn read(matrix: &Path, nodes: &Path) -> Result<Self, ElasticDataError> {
        let (matrix_file, nodes_file) = (matrix.display().to_string(), nodes.display().to_string());
        Self::parse(
            &read_text(matrix, &matrix_file)?,
            &matrix_file,
            &read_text(nodes, &nodes_file)?,
            &nodes_file,
        )
    }

    /// [`FeCompliance::read`] on file contents; `matrix_file` and
    /// `nodes_file` name the files in messages.
    ///
    /// # Errors
    /// [`ElasticDataError`] naming the file and line of the first problem.
    pub fn parse(
        matrix_text: &str,
        matrix_file: &str,
        nodes_text: &str,
        nodes_file: &str,
    ) -> Result<Self, ElasticDataError> {
        let records = csv_records(nodes_text, nodes_file, &["node", "theta_deg", "z_m"])?;
        let file = parse_matrix_market(matrix_text, matrix_file)?;
        if file.n != records.len() {
            return Err(ElasticDataError::file(
                matrix_file,
                format!(
                    "{n} × {n} matrix but {nodes_file} has {} nodes",
                    records.len(),
                    n = file.n
                ),
            ));
        }
        let (nodes, node_lines, node_base) = order_nodes(&records, nodes_file)?;
        let matrix = file.into_dense(matrix_file)?;
        check_symmetric(&matrix, nodes.len(), matrix_file)?;
        Ok(Self {
            matrix_file: matrix_file.to_owned(),
            nodes_file: nodes_file.to_owned(),
            matrix: symmetrised(&matrix, nodes.len()),
            nodes,
            node_lines,
            node_base,
        })
    }

    /// Number of FE nodes `N`.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are no nodes (never, for a parsed compliance).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The symmetrised matrix, `N × N` row-major, m/N.
    pub fn matrix(&self) -> &[f64] {
        &self.matrix
    }

    /// The FE surface nodes in matrix-row order.
    pub fn nodes(&self) -> &[SurfacePoint] {
        &self.nodes
    }

    /// The matrix file as given (for messages).
    pub fn matrix_file(&self) -> &str {
        &self.matrix_file
    }

    /// The interpolation operator from the FE nodes to the film grid of a
    /// bearing of radius `radius_m`.
    ///
    /// # Errors
    /// A film node outside the FE node cover (or a degenerate node set),
    /// naming the node file.
    pub fn interpolation(
        &self,
        grid: &Grid<f64>,
        radius_m: f64,
    ) -> Result<Interpolation, ElasticDataError> {
        Interpolation::new(&self.nodes, grid, radius_m)
            .map_err(|e| map_error(e, &self.nodes_file, &self.node_lines, "FE node"))
    }

    /// The dense film-grid compliance `I C_fe Iᵀ`, `N_film × N_film`
    /// row-major, m/N, exactly symmetric.
    ///
    /// # Panics
    /// If `interpolation` was not built from these nodes (`n_points ≠ N`).
    pub fn film_matrix(&self, interpolation: &Interpolation) -> Vec<f64> {
        let n = self.len();
        assert_eq!(interpolation.n_points(), n, "interpolation of other nodes");
        let n_film = interpolation.n_film();
        // T = I C (N_film × N), then C_film = T Iᵀ.
        let mut t = vec![0.0; n_film * n];
        for (k, t_row) in t.chunks_exact_mut(n).enumerate() {
            for (c, w) in interpolation.row(k) {
                let c_row = &self.matrix[c * n..(c + 1) * n];
                t_row.iter_mut().zip(c_row).for_each(|(a, b)| *a += w * b);
            }
        }
        // The lower triangle, mirrored: exactly symmetric.
        let mut film = vec![0.0; n_film * n_film];
        for (k, t_row) in t.chunks_exact(n).enumerate() {
            for l in 0..=k {
                let value = interpolation.row(l).map(|(c, w)| w * t_row[c]).sum();
                film[k * n_film + l] = value;
                film[l * n_film + k] = value;
            }
        }
        film
    }

    /// Reads distributed inertia loads on the FE nodes (module docs) and
    /// turns them into film-grid displacements with `interpolation`.
    ///
    /// # Errors
    /// [`ElasticDataError`] naming the file and line of the first problem.
    ///
    /// # Panics
    /// If `interpolation` was not built from these nodes.
    pub fn read_inertia_loads(
        &self,
        path: &Path,
        interpolation: &Interpolation,
    ) -> Result<InertiaDisplacements, ElasticDataError> {
        let file = path.display().to_string();
        self.parse_inertia_loads(&read_text(path, &file)?, &file, interpolation)
    }

    /// [`FeCompliance::read_inertia_loads`] on the file's contents; `file`
    /// names it in messages.
    ///
    /// # Errors
    /// [`ElasticDataError`] naming the file and line of the first problem.
    ///
    /// # Panics
    /// If `interpolation` was not built from these nodes.
    pub fn parse_inertia_loads(
        &self,
        text: &str,
        file: &str,
        interpolation: &Interpolation,
    ) -> Result<InertiaDisplacements, ElasticDataError> {
        let records = csv_records(text, file, &["crank_deg", "node", "force_n"])?;
        let mut loads = records
            .iter()
            .map(|(line, record)| self.load_record(record, file, *line))
            .collect::<Result<Vec<_>, _>>()?;
        if loads.is_empty() {
            return Err(ElasticDataError::file(file, "no load lines"));
        }
        loads.sort_by(|a, b| {
            a.crank_deg
                .total_cmp(&b.crank_deg)
                .then(a.row.cmp(&b.row))
                .then(a.line.cmp(&b.line))
        });
        if let Some(w) = loads
            .windows(2)
            .find(|w| (w[0].crank_deg, w[0].row) == (w[1].crank_deg, w[1].row))
        {
            return Err(ElasticDataError::line(
                file,
                w[1].line,
                format!(
                    "node {} at crank angle {}° repeats line {} (angles modulo 720°)",
                    w[1].row + self.node_base,
                    w[1].crank_deg,
                    w[0].line
                ),
            ));
        }
        let (angles_deg, fields) = loads
            .chunk_by(|a, b| a.crank_deg == b.crank_deg)
            .map(|set| {
                let mut force = vec![0.0; self.len()];
                set.iter().for_each(|load| force[load.row] = load.force_n);
                (set[0].crank_deg, interpolation.apply(&self.times(&force)))
            })
            .unzip();
        Ok(InertiaDisplacements { angles_deg, fields })
    }

    /// One line of an inertia load file.
    fn load_record(
        &self,
        record: &csv::StringRecord,
        file: &str,
        line: usize,
    ) -> Result<NodalLoad, ElasticDataError> {
        let n = self.len();
        let crank_deg = finite_field(record, 0, "crank_deg", file, line)?.rem_euclid(720.0);
        let text = record.get(1).unwrap_or("");
        let row = text
            .parse::<usize>()
            .ok()
            .and_then(|number| number.checked_sub(self.node_base))
            .filter(|&row| row < n)
            .ok_or_else(|| {
                ElasticDataError::line(
                    file,
                    line,
                    format!(
                        "node `{text}` is not one of the matrix rows {}…{}",
                        self.node_base,
                        n - 1 + self.node_base
                    ),
                )
            })?;
        Ok(NodalLoad {
            crank_deg,
            row,
            force_n: finite_field(record, 2, "force_n", file, line)?,
            line,
        })
    }

    /// The FE displacements `C f` of the nodal forces `f`.
    fn times(&self, force: &[f64]) -> Vec<f64> {
        self.matrix
            .chunks_exact(self.len())
            .map(|row| row.iter().zip(force).map(|(c, f)| c * f).sum())
            .collect()
    }
}

/// One nodal load of an inertia load file.
#[derive(Debug, Clone, Copy)]
struct NodalLoad {
    /// Crank angle, in `[0, 720)` deg.
    crank_deg: f64,
    /// Matrix row (0-based).
    row: usize,
    /// Radial force (N).
    force_n: f64,
    /// Line in the file.
    line: usize,
}

/// Film-grid displacements of distributed inertia loads, `I C_fe f(φ)` (m,
/// film node order), at the crank angles of the load file.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaDisplacements {
    angles_deg: Vec<f64>,
    fields: Vec<Vec<f64>>,
}

impl InertiaDisplacements {
    /// The crank angles of the load sets (deg, in `[0, 720)`, increasing).
    pub fn angles_deg(&self) -> &[f64] {
        &self.angles_deg
    }

    /// Writes `δ_inertia(φ)` at crank angle `crank_deg` (any real, periodic
    /// over 720°) into `out`: linear in φ between the neighbouring load sets,
    /// across 720° ≡ 0° too; constant for a single set.
    ///
    /// # Panics
    /// If `out` is not one value per film node.
    pub fn at_into(&self, crank_deg: f64, out: &mut [f64]) {
        let angles = &self.angles_deg;
        let phi = crank_deg.rem_euclid(720.0);
        let hi = angles.partition_point(|&a| a <= phi);
        let lo = if hi == 0 { angles.len() - 1 } else { hi - 1 };
        let hi = hi % angles.len();
        let span = (angles[hi] - angles[lo]).rem_euclid(720.0);
        let t = if span > 0.0 {
            (phi - angles[lo]).rem_euclid(720.0) / span
        } else {
            0.0
        };
        assert_eq!(out.len(), self.fields[lo].len(), "one value per film node");
        for ((o, a), b) in out.iter_mut().zip(&self.fields[lo]).zip(&self.fields[hi]) {
            *o = (1.0 - t) * a + t * b;
        }
    }
}

/// Reads a whole text file.
pub(crate) fn read_text(path: &Path, file: &str) -> Result<String, ElasticDataError> {
    crate::input::read_text(path, crate::input::DATA_FILE_LIMIT)
        .map_err(|e| ElasticDataError::file(file, format!("cannot read the file: {e}")))
}

/// Turns a [`MapError`] of the points of `file` (point `p` on line
/// `lines[p]`) into a message; `what` names the points ("FE node").
pub(crate) fn map_error(
    error: MapError,
    file: &str,
    lines: &[usize],
    what: &str,
) -> ElasticDataError {
    let line_of = |p: usize| lines.get(p).copied().unwrap_or(0);
    match error {
        MapError::NonFinite { index } => {
            ElasticDataError::line(file, line_of(index), "coordinate is not finite")
        }
        MapError::Duplicate { first, second } => {
            let (a, b) = (line_of(first), line_of(second));
            let (a, b) = (a.min(b), a.max(b));
            ElasticDataError::line(
                file,
                b,
                format!("{what} at the same place as line {a} (θ taken modulo 360°)"),
            )
        }
        MapError::OutsideCover { theta_deg, z_mm } => ElasticDataError::file(
            file,
            format!(
                "film node θ = {theta_deg:.1}°, z = {z_mm:.1} mm lies outside the {what} cover"
            ),
        ),
        other => ElasticDataError::file(file, other.to_string()),
    }
}

/// The data records of a CSV `text` with the header `header` (checked,
/// trimmed, case-insensitive), each with its 1-based line and exactly
/// `header.len()` fields. `#` lines are comments.
pub(crate) fn csv_records(
    text: &str,
    file: &str,
    header: &[&str],
) -> Result<Vec<(usize, csv::StringRecord)>, ElasticDataError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(without_bom(text).as_bytes());
    let text = without_bom(text);
    let mut records = Vec::new();
    let mut header_seen = false;
    for result in reader.records() {
        let record = result.map_err(|e| csv_error(&e, text, file))?;
        let line = record.position().map_or(0, |p| line_of(text, p) as usize);
        if !header_seen {
            let matches = record.len() == header.len()
                && record
                    .iter()
                    .zip(header)
                    .all(|(a, b)| a.eq_ignore_ascii_case(b));
            if !matches {
                let found: Vec<&str> = record.iter().collect();
                return Err(ElasticDataError::line(
                    file,
                    line,
                    format!(
                        "header must be `{}`, found `{}`",
                        header.join(","),
                        found.join(",")
                    ),
                ));
            }
            header_seen = true;
        } else if record.len() != header.len() {
            return Err(ElasticDataError::line(
                file,
                line,
                format!(
                    "{} fields, expected {} ({})",
                    record.len(),
                    header.len(),
                    header.join(",")
                ),
            ));
        } else {
            records.push((line, record));
        }
    }
    if !header_seen {
        return Err(ElasticDataError::file(file, "empty file: no header"));
    }
    Ok(records)
}

/// `text` without a leading UTF-8 byte-order mark.
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A CSV reader error as one line.
fn csv_error(error: &csv::Error, text: &str, file: &str) -> ElasticDataError {
    let message = match error.kind() {
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_owned(),
        _ => error.to_string(),
    };
    match error.position() {
        Some(p) => ElasticDataError::line(file, line_of(text, p) as usize, message),
        None => ElasticDataError::file(file, message),
    }
}

/// Field `index` (named `name`) of a record as a finite number.
pub(crate) fn finite_field(
    record: &csv::StringRecord,
    index: usize,
    name: &str,
    file: &str,
    line: usize,
) -> Result<f64, ElasticDataError> {
    let text = record.get(index).unwrap_or("");
    let value: f64 = text.parse().map_err(|_| {
        ElasticDataError::line(file, line, format!("{name} `{text}` is not a number"))
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ElasticDataError::line(
            file,
            line,
            format!("{name} `{text}` is not finite"),
        ))
    }
}

/// The nodes in matrix-row order, with their lines and the numbering base
/// (0 or 1), checking that every row has exactly one line (`records.len()`
/// equals the matrix size).
fn order_nodes(
    records: &[(usize, csv::StringRecord)],
    file: &str,
) -> Result<(Vec<SurfacePoint>, Vec<usize>, usize), ElasticDataError> {
    let n = records.len();
    let mut numbers = Vec::with_capacity(n);
    for (line, record) in records {
        let text = record.get(0).unwrap_or("");
        let number: usize = text.parse().map_err(|_| {
            ElasticDataError::line(file, *line, format!("node `{text}` is not a row number"))
        })?;
        numbers.push(number);
    }
    let base = usize::from(!numbers.contains(&0));
    let mut slots: Vec<Option<(SurfacePoint, usize)>> = vec![None; n];
    for ((line, record), number) in records.iter().zip(numbers) {
        let row = number - base;
        let point = SurfacePoint {
            theta_deg: finite_field(record, 1, "theta_deg", file, *line)?,
            z_m: finite_field(record, 2, "z_m", file, *line)?,
        };
        match slots.get_mut(row) {
            None => {
                return Err(ElasticDataError::line(
                    file,
                    *line,
                    format!(
                        "node {number} outside the matrix rows {base}…{}",
                        n - 1 + base
                    ),
                ));
            }
            Some(Some((_, first))) => {
                return Err(ElasticDataError::line(
                    file,
                    *line,
                    format!("node {number} repeats line {first}"),
                ));
            }
            Some(slot) => *slot = Some((point, *line)),
        }
    }
    // n lines, n rows, no row twice: every row is filled.
    let (nodes, lines) = slots.into_iter().flatten().unzip();
    Ok((nodes, lines, base))
}

/// Storage of a Matrix Market file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    Coordinate,
    Array,
}

/// One stored value: 0-based row and column, and its line.
#[derive(Debug, Clone, Copy)]
struct Entry {
    row: usize,
    col: usize,
    value: f64,
    line: usize,
}

/// A parsed square Matrix Market file, not yet dense.
#[derive(Debug)]
struct MatrixFile {
    n: usize,
    symmetric: bool,
    entries: Vec<Entry>,
}

/// The data lines of `text` (skipping `%` and blank lines) with their
/// 1-based line numbers, after the header line.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .skip(1)
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('%'))
}

/// Parses a square real Matrix Market file (module docs).
fn parse_matrix_market(text: &str, file: &str) -> Result<MatrixFile, ElasticDataError> {
    let text = without_bom(text);
    let (layout, symmetric) = parse_header(text.lines().next().unwrap_or(""), file)?;
    let mut lines = data_lines(text);
    let (size_line, size) = lines
        .next()
        .ok_or_else(|| ElasticDataError::file(file, "no size line after the header"))?;
    let tokens: Vec<&str> = size.split_whitespace().collect();
    let expected_tokens = if layout == Layout::Coordinate { 3 } else { 2 };
    if tokens.len() != expected_tokens {
        return Err(ElasticDataError::line(
            file,
            size_line,
            format!("size line must hold {expected_tokens} integers, found `{size}`"),
        ));
    }
    let numbers = tokens
        .iter()
        .map(|t| {
            t.parse::<usize>().map_err(|_| {
                ElasticDataError::line(file, size_line, format!("size `{t}` is not an integer"))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (rows, cols) = (numbers[0], numbers[1]);
    if rows != cols || rows == 0 {
        return Err(ElasticDataError::line(
            file,
            size_line,
            format!("{rows} × {cols} matrix: a compliance is square and not empty"),
        ));
    }
    let stored = match layout {
        Layout::Coordinate => Some(numbers[2]),
        Layout::Array if symmetric => rows
            .checked_add(1)
            .and_then(|r| r.checked_mul(rows))
            .map(|v| v / 2),
        Layout::Array => rows.checked_mul(rows),
    }
    .ok_or_else(|| {
        ElasticDataError::line(file, size_line, format!("{rows} × {rows} is too large"))
    })?;
    let entries = match layout {
        Layout::Coordinate => coordinate_entries(lines, rows, file)?,
        Layout::Array => array_entries(lines, rows, symmetric, file)?,
    };
    if entries.len() != stored {
        return Err(ElasticDataError::line(
            file,
            size_line,
            format!("{stored} entries announced, {} found", entries.len()),
        ));
    }
    if symmetric && let Some(e) = entries.iter().find(|e| e.col > e.row) {
        return Err(ElasticDataError::line(
            file,
            e.line,
            format!(
                "entry ({}, {}) above the diagonal in a symmetric file (store the lower triangle)",
                e.row + 1,
                e.col + 1
            ),
        ));
    }
    Ok(MatrixFile {
        n: rows,
        symmetric,
        entries,
    })
}

/// The header line: layout and whether the storage is symmetric.
fn parse_header(header: &str, file: &str) -> Result<(Layout, bool), ElasticDataError> {
    let lower = header.trim().to_ascii_lowercase();
    let words: Vec<&str> = lower.split_whitespace().collect();
    let bad = |what: &str| ElasticDataError::line(file, 1, what.to_owned());
    if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
        return Err(bad(
            "header must be `%%MatrixMarket matrix <coordinate|array> real <general|symmetric>`",
        ));
    }
    let layout = match words[2] {
        "coordinate" => Layout::Coordinate,
        "array" => Layout::Array,
        other => {
            return Err(bad(&format!(
                "format `{other}`: expected coordinate or array"
            )));
        }
    };
    if !matches!(words[3], "real" | "integer") {
        return Err(bad(&format!("field `{}`: a compliance is real", words[3])));
    }
    let symmetric = match words[4] {
        "general" => false,
        "symmetric" => true,
        other => {
            return Err(bad(&format!(
                "symmetry `{other}`: expected general or symmetric"
            )));
        }
    };
    Ok((layout, symmetric))
}

/// A value token as a finite number (Fortran `D` exponents accepted).
fn parse_value(token: &str, file: &str, line: usize) -> Result<f64, ElasticDataError> {
    let value = token
        .parse::<f64>()
        .or_else(|_| token.replace(['D', 'd'], "e").parse::<f64>())
        .map_err(|_| {
            ElasticDataError::line(file, line, format!("value `{token}` is not a number"))
        })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ElasticDataError::line(
            file,
            line,
            format!("value `{token}` is not finite"),
        ))
    }
}

/// The entries of a coordinate file: `row col value` per line, 1-based.
fn coordinate_entries<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    n: usize,
    file: &str,
) -> Result<Vec<Entry>, ElasticDataError> {
    lines
        .map(|(line, text)| {
            let tokens: Vec<&str> = text.split_whitespace().collect();
            let [r, c, v] = tokens[..] else {
                return Err(ElasticDataError::line(
                    file,
                    line,
                    format!("expected `row column value`, found `{text}`"),
                ));
            };
            let index = |t: &str| {
                t.parse::<usize>().ok().filter(|&i| i >= 1).ok_or_else(|| {
                    ElasticDataError::line(
                        file,
                        line,
                        format!("index `{t}` is not a 1-based row number"),
                    )
                })
            };
            let (row, col) = (index(r)?, index(c)?);
            if row > n || col > n {
                return Err(ElasticDataError::line(
                    file,
                    line,
                    format!("entry ({row}, {col}) outside a {n} × {n} matrix"),
                ));
            }
            Ok(Entry {
                row: row - 1,
                col: col - 1,
                value: parse_value(v, file, line)?,
                line,
            })
        })
        .collect()
}

/// The entries of an array file: values column by column (the lower
/// triangle only when symmetric), any number per line.
fn array_entries<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    n: usize,
    symmetric: bool,
    file: &str,
) -> Result<Vec<Entry>, ElasticDataError> {
    let (mut row, mut col) = (0, 0);
    let mut entries = Vec::new();
    for (line, text) in lines {
        for token in text.split_whitespace() {
            if col == n {
                return Err(ElasticDataError::line(
                    file,
                    line,
                    format!("more values than a {n} × {n} matrix stores"),
                ));
            }
            entries.push(Entry {
                row,
                col,
                value: parse_value(token, file, line)?,
                line,
            });
            row += 1;
            if row == n {
                col += 1;
                row = if symmetric { col } else { 0 };
            }
        }
    }
    Ok(entries)
}

impl MatrixFile {
    /// The dense `n × n` row-major matrix (mirrored if stored symmetric).
    fn into_dense(mut self, file: &str) -> Result<Vec<f64>, ElasticDataError> {
        let n = self.n;
        self.entries.sort_by_key(|e| (e.row, e.col, e.line));
        if let Some(w) = self
            .entries
            .windows(2)
            .find(|w| (w[0].row, w[0].col) == (w[1].row, w[1].col))
        {
            return Err(ElasticDataError::line(
                file,
                w[1].line,
                format!(
                    "entry ({}, {}) repeats line {}",
                    w[1].row + 1,
                    w[1].col + 1,
                    w[0].line
                ),
            ));
        }
        let mut dense = vec![0.0; n * n];
        for e in &self.entries {
            dense[e.row * n + e.col] = e.value;
            if self.symmetric {
                dense[e.col * n + e.row] = e.value;
            }
        }
        Ok(dense)
    }
}

/// Checks `|C_ij − C_ji| ≤ SYMMETRY_TOLERANCE · max |C|`.
fn check_symmetric(matrix: &[f64], n: usize, file: &str) -> Result<(), ElasticDataError> {
    let scale = matrix.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tolerance = SYMMETRY_TOLERANCE * scale;
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (matrix[i * n + j], matrix[j * n + i]);
            if (a - b).abs() > tolerance {
                return Err(ElasticDataError::file(
                    file,
                    format!(
                        "matrix is not symmetric: C({}, {}) = {a:e} vs C({}, {}) = {b:e} (tolerance {SYMMETRY_TOLERANCE:e} of max |C| = {scale:e})",
                        i + 1,
                        j + 1,
                        j + 1,
                        i + 1
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `(C + Cᵀ)/2`.
fn symmetrised(matrix: &[f64], n: usize) -> Vec<f64> {
    (0..n * n)
        .map(|k| 0.5 * (matrix[k] + matrix[(k % n) * n + k / n]))
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use bigend_kernel::grid::AxialBoundary;

    const R: f64 = 0.025;

    /// The synthetic 13 × 5-node compliance of `tests/data/elastic/`.
    pub(crate) fn synthetic() -> FeCompliance {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/elastic");
        FeCompliance::read(
            &dir.join("synthetic_c.mtx"),
            &dir.join("synthetic_nodes.csv"),
        )
        .unwrap()
    }

    /// The 24 × 5 film grid of the synthetic bearing (L = 20 mm, R = 25 mm).
    pub(crate) fn film_grid() -> Grid<f64> {
        Grid::new(24, 5, 0.02 / R, AxialBoundary::Ambient).unwrap()
    }

    const NODES: &str = "node,theta_deg,z_m\n1,0,0\n2,120,0\n3,240,0\n";

    fn message(matrix: &str, nodes: &str) -> String {
        FeCompliance::parse(matrix, "c.mtx", nodes, "nodes.csv")
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn synthetic_files_are_read() {
        let c = synthetic();
        assert_eq!(c.len(), 65);
        assert_eq!(
            c.nodes()[6],
            SurfacePoint {
                theta_deg: 360.0 / 13.0,
                z_m: -0.005
            }
        );
        assert!((c.matrix()[0] - 2.1e-9).abs() < 1e-24);
        assert_eq!(c.matrix()[64 * 65 + 3], c.matrix()[3 * 65 + 64]);
    }

    #[test]
    fn formats_agree() {
        let symmetric = "%%MatrixMarket matrix coordinate real symmetric\n% c\n3 3 5\n1 1 4\n2 1 1\n2 2 5\n3 2 2\n3 3 6\n";
        let general = "%%MatrixMarket matrix coordinate real general\n3 3 7\n1 1 4\n1 2 1\n2 1 1\n2 2 5\n2 3 2\n3 2 2\n3 3 6\n";
        let array = "%%MatrixMarket matrix array real general\n3 3\n4\n1\n0\n1\n5\n2\n0\n2\n6\n";
        let array_symmetric =
            "\u{feff}%%MATRIXMARKET matrix array real symmetric\n\n3 3\n4 1 0\n5 2\n6.0D0\n";
        let nodes = "\u{feff}node,theta_deg,z_m\n2,120,0\n0,0,0\n1,240,0\n";
        let read = |m: &str| FeCompliance::parse(m, "c.mtx", nodes, "nodes.csv").unwrap();
        let reference = read(symmetric);
        assert_eq!(
            reference.matrix(),
            &[4.0, 1.0, 0.0, 1.0, 5.0, 2.0, 0.0, 2.0, 6.0]
        );
        for other in [general, array, array_symmetric] {
            assert_eq!(read(other).matrix(), reference.matrix());
        }
        // 0-based nodes, in file order 2, 0, 1.
        assert_eq!(reference.nodes()[1].theta_deg, 240.0);
        assert_eq!(reference.nodes()[2].theta_deg, 120.0);
    }

    #[test]
    fn matrix_errors_name_the_line() {
        let header = "%%MatrixMarket matrix coordinate real general\n";
        let cases = [
            (
                "3 3 1\n3 9 1e-9\n",
                "c.mtx line 3: entry (3, 9) outside a 3 × 3 matrix",
            ),
            (
                "3 3 1\n0 1 1e-9\n",
                "c.mtx line 3: index `0` is not a 1-based row number",
            ),
            (
                "3 3 1\n99999999999999999999999 1 1\n",
                "c.mtx line 3: index `99999999999999999999999` is not a 1-based row number",
            ),
            (
                "3 3 1\n1 1 NaN\n",
                "c.mtx line 3: value `NaN` is not finite",
            ),
            ("3 3 1\n1 1 x\n", "c.mtx line 3: value `x` is not a number"),
            (
                "3 3 1\n1 1\n",
                "c.mtx line 3: expected `row column value`, found `1 1`",
            ),
            (
                "3 3 2\n1 1 1\n",
                "c.mtx line 2: 2 entries announced, 1 found",
            ),
            (
                "3 3 2\n1 1 1\n%\n1 1 2\n",
                "c.mtx line 5: entry (1, 1) repeats line 3",
            ),
            (
                "3 4 0\n",
                "c.mtx line 2: 3 × 4 matrix: a compliance is square and not empty",
            ),
            (
                "3 3\n",
                "c.mtx line 2: size line must hold 3 integers, found `3 3`",
            ),
            (
                "99999999999999999999999 3 0\n",
                "c.mtx line 2: size `99999999999999999999999` is not an integer",
            ),
            (
                "1000000000 1000000000 0\n",
                "c.mtx: 1000000000 × 1000000000 matrix but nodes.csv has 3 nodes",
            ),
            ("", "c.mtx: no size line after the header"),
            (
                "3 3 2\n1 2 1e-9\n2 1 2e-9\n",
                "c.mtx: matrix is not symmetric: C(1, 2) = 1e-9 vs C(2, 1) = 2e-9 (tolerance 1e-8 of max |C| = 2e-9)",
            ),
        ];
        for (body, expected) in cases {
            assert_eq!(message(&format!("{header}{body}"), NODES), expected);
        }
        assert_eq!(
            message(
                "%%MatrixMarket matrix coordinate real symmetric\n3 3 1\n1 2 1\n",
                NODES
            ),
            "c.mtx line 3: entry (1, 2) above the diagonal in a symmetric file (store the lower triangle)"
        );
        assert_eq!(
            message(
                "%%MatrixMarket matrix array real general\n3 3\n1 2 3 4 5 6 7 8 9\n10\n",
                NODES
            ),
            "c.mtx line 4: more values than a 3 × 3 matrix stores"
        );
        assert_eq!(
            message(
                "%%MatrixMarket matrix array real general\n18446744073709551615 18446744073709551615\n",
                NODES
            ),
            "c.mtx line 2: 18446744073709551615 × 18446744073709551615 is too large"
        );
        assert_eq!(
            message(
                "%%MatrixMarket matrix array real symmetric\n18446744073709551615 18446744073709551615\n",
                NODES
            ),
            "c.mtx line 2: 18446744073709551615 × 18446744073709551615 is too large"
        );
        assert_eq!(
            message("%%MatrixMarket matrix coordinate complex general\n", NODES),
            "c.mtx line 1: field `complex`: a compliance is real"
        );
        assert_eq!(
            message("%%MatrixMarket matrix coordinate real hermitian\n", NODES),
            "c.mtx line 1: symmetry `hermitian`: expected general or symmetric"
        );
        assert_eq!(
            message("3 3 0\n", NODES),
            "c.mtx line 1: header must be `%%MatrixMarket matrix <coordinate|array> real <general|symmetric>`"
        );
    }

    #[test]
    fn node_errors_name_the_line() {
        let matrix = "%%MatrixMarket matrix coordinate real general\n3 3 0\n";
        let cases = [
            (
                "node,theta,z_m\n",
                "nodes.csv line 1: header must be `node,theta_deg,z_m`, found `node,theta,z_m`",
            ),
            (
                "node,theta_deg,z_m\n1,0,0\n2,120,0\n4,240,0\n",
                "nodes.csv line 4: node 4 outside the matrix rows 1…3",
            ),
            (
                "node,theta_deg,z_m\n1,0,0\n2,120,0\n2,240,0\n",
                "nodes.csv line 4: node 2 repeats line 3",
            ),
            (
                "node,theta_deg,z_m\n1,0,0\n-2,120,0\n3,240,0\n",
                "nodes.csv line 3: node `-2` is not a row number",
            ),
            (
                "node,theta_deg,z_m\n1,0,0\n2,inf,0\n3,240,0\n",
                "nodes.csv line 3: theta_deg `inf` is not finite",
            ),
            (
                "# FE export\nnode,theta_deg,z_m\n1,0,0\n2,120\n3,240,0\n",
                "nodes.csv line 4: 2 fields, expected 3 (node,theta_deg,z_m)",
            ),
            (
                "node,theta_deg,z_m\n1,0,0\n2,120,0\n",
                "c.mtx: 3 × 3 matrix but nodes.csv has 2 nodes",
            ),
        ];
        for (nodes, expected) in cases {
            assert_eq!(message(matrix, nodes), expected);
        }
    }

    #[test]
    fn film_node_outside_the_fe_cover_is_named() {
        let c = synthetic();
        // A 30 mm wide film on nodes spanning 20 mm.
        let wide = Grid::new(24, 5, 0.03 / R, AxialBoundary::Ambient).unwrap();
        assert_eq!(
            c.interpolation(&wide, R).unwrap_err().to_string(),
            format!(
                "{}/tests/data/elastic/synthetic_nodes.csv: film node θ = 0.0°, z = -15.0 mm lies outside the FE node cover",
                env!("CARGO_MANIFEST_DIR")
            )
        );
    }

    #[test]
    fn film_matrix_is_symmetric_and_matches_at_coinciding_nodes() {
        let c = synthetic();
        let grid = film_grid();
        let map = c.interpolation(&grid, R).unwrap();
        let film = c.film_matrix(&map);
        let n = map.n_film();
        for k in 0..n {
            for l in 0..k {
                assert_eq!(film[k * n + l], film[l * n + k]);
            }
        }
        // Film node (0, j) coincides with FE node j (θ = 0, same z).
        for j in 0..5 {
            for jj in 0..5 {
                let expected = c.matrix()[j * 65 + jj];
                assert!((film[j * n + jj] - expected).abs() < 1e-12 * expected);
            }
        }
    }

    #[test]
    fn inertia_loads_interpolate_periodically_in_crank_angle() {
        let c = synthetic();
        let map = c.interpolation(&film_grid(), R).unwrap();
        let text = "crank_deg,node,force_n\n0,33,100\n360,33,200\n360,1,-50\n-20,33,-10\n";
        let loads = c.parse_inertia_loads(text, "inertia.csv", &map).unwrap();
        assert_eq!(loads.angles_deg(), &[0.0, 360.0, 700.0]);
        let delta = |phi: f64| {
            let mut out = vec![0.0; map.n_film()];
            loads.at_into(phi, &mut out);
            out
        };
        let field = |f33: f64, f1: f64| {
            let mut f = vec![0.0; 65];
            (f[32], f[0]) = (f33, f1);
            map.apply(&c.times(&f))
        };
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
        assert!(close(&delta(0.0), &field(100.0, 0.0)));
        assert!(close(&delta(180.0), &field(150.0, -25.0)));
        assert!(close(&delta(1430.0), &field(45.0, 0.0)));
        assert!(delta(180.0).iter().any(|&d| d > 1e-8));
    }

    #[test]
    fn inertia_load_file_is_read() {
        let c = synthetic();
        let map = c.interpolation(&film_grid(), R).unwrap();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/elastic");
        let loads = c
            .read_inertia_loads(&dir.join("inertia_loads.csv"), &map)
            .unwrap();
        assert_eq!(loads.angles_deg().len(), 8);
        let mut at_0 = vec![0.0; map.n_film()];
        let mut at_45 = vec![0.0; map.n_film()];
        loads.at_into(0.0, &mut at_0);
        loads.at_into(45.0, &mut at_45);
        // Linear between 40 N at 0° and 40 cos 90° ≈ 0 N at 90°.
        for (a, b) in at_0.iter().zip(&at_45) {
            assert!((b - 0.5 * a).abs() < 1e-12 * a.abs().max(1e-9));
        }
        // The loaded nodes (θ = 0) open the gap most.
        let max = at_0.iter().cloned().fold(f64::MIN, f64::max);
        assert_eq!(max, at_0[2]);
    }

    #[test]
    fn inertia_load_errors_name_the_line() {
        let c = synthetic();
        let map = c.interpolation(&film_grid(), R).unwrap();
        let message = |text: &str| {
            c.parse_inertia_loads(text, "inertia.csv", &map)
                .unwrap_err()
                .to_string()
        };
        let h = "crank_deg,node,force_n\n";
        assert_eq!(
            message(&format!("{h}0,66,1\n")),
            "inertia.csv line 2: node `66` is not one of the matrix rows 1…65"
        );
        assert_eq!(
            message(&format!("{h}0,0,1\n")),
            "inertia.csv line 2: node `0` is not one of the matrix rows 1…65"
        );
        assert_eq!(
            message(&format!("{h}0,3,1\n720,3,2\n")),
            "inertia.csv line 3: node 3 at crank angle 0° repeats line 2 (angles modulo 720°)"
        );
        assert_eq!(
            message(&format!("{h}0,3,NaN\n")),
            "inertia.csv line 2: force_n `NaN` is not finite"
        );
        assert_eq!(message(h), "inertia.csv: no load lines");
    }
}
