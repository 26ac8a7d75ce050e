//! Fretting wear at the shell back from an imported contact history
//! (seed 001, `PHYSICS.md` §6):
//!
//! ```text
//! Δh_k = Σ_i k_g p_k^i |Δs_k^i|
//! ```
//!
//! over the `M` crank angles `i` of the history (seed 001 uses 26, from FE),
//! per shell-back node `k`, with the contact pressure `p_k^i` (Pa) and the
//! slip `Δs_k^i` (m) the node makes at crank angle `i` (since the previous
//! crank angle of the history).
//!
//! The CSV has the header `node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m`,
//! one line per node and step in any order, `#` lines are comments. A node
//! keeps its position over the steps; a (node, step) pair appears once;
//! pressures are non-negative. Errors name the file and line.

use bigend_formulations::archard::archard_depth;
use serde::Serialize;

use crate::case::FrettingInput;
use crate::elastic::import::{ElasticDataError, csv_records, finite_field, read_text};

/// Header of a fretting history.
pub const FRETTING_COLUMNS: [&str; 7] = [
    "node",
    "theta_deg",
    "z_m",
    "step",
    "crank_deg",
    "contact_pressure_pa",
    "slip_m",
];

/// Largest disagreement of a node's position between two of its lines
/// (degrees, m): FE exports print one position the same way every step.
const POSITION_TOLERANCE: f64 = 1e-9;

/// The fretting wear of one shell-back node (one row of `fretting.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrettingNode {
    /// Node number as in the history.
    pub node: u64,
    /// Shell angle, degrees.
    pub theta_deg: f64,
    /// Axial position, m.
    pub z_m: f64,
    /// Wear depth `Σ_i k_g p^i |Δs^i|`, m.
    pub wear_m: f64,
    /// Largest `|Δs^i|` of the node, m.
    pub max_slip_m: f64,
    /// Steps of the history at the node.
    pub steps: u32,
}

/// The fretting wear of a history.
#[derive(Debug, Clone, PartialEq)]
pub struct Fretting {
    /// Per node, by node number.
    pub nodes: Vec<FrettingNode>,
    /// Distinct steps (crank angles) of the history.
    pub steps: usize,
    /// The wear coefficient used, m²/N.
    pub coefficient: f64,
}

impl Fretting {
    /// The node of largest wear (the first on ties), if any.
    pub fn max_wear(&self) -> Option<&FrettingNode> {
        self.nodes
            .iter()
            .fold(None, |best: Option<&FrettingNode>, n| match best {
                Some(b) if b.wear_m >= n.wear_m => Some(b),
                _ => Some(n),
            })
    }

    /// The largest slip of any node and step, m.
    pub fn max_slip(&self) -> f64 {
        self.nodes.iter().map(|n| n.max_slip_m).fold(0.0, f64::max)
    }
}

/// Reads the history of `input` and sums its wear.
///
/// # Errors
/// [`ElasticDataError`] naming the file and line of the first problem.
pub fn read_fretting(input: &FrettingInput) -> Result<Fretting, ElasticDataError> {
    let file = input.history.display().to_string();
    parse_fretting(&read_text(&input.history, &file)?, &file, input.coefficient)
}

/// [`read_fretting`] on the file's contents `text` with coefficient `k_g`
/// (m²/N); `file` names it in messages.
///
/// # Errors
/// [`ElasticDataError`] naming the file and line of the first problem.
pub fn parse_fretting(text: &str, file: &str, k_g: f64) -> Result<Fretting, ElasticDataError> {
    let records = csv_records(text, file, &FRETTING_COLUMNS)?;
    if records.is_empty() {
        return Err(ElasticDataError::file(file, "no history lines"));
    }
    let integer = |record: &csv::StringRecord, index: usize, name: &str, line: usize| {
        let text = record.get(index).unwrap_or("");
        text.parse::<u64>().map_err(|_| {
            ElasticDataError::line(
                file,
                line,
                format!("{name} `{text}` is not a non-negative integer"),
            )
        })
    };
    let mut entries = Vec::with_capacity(records.len());
    for (line, record) in &records {
        let line = *line;
        let entry = Entry {
            node: integer(record, 0, "node", line)?,
            theta_deg: finite_field(record, 1, "theta_deg", file, line)?,
            z_m: finite_field(record, 2, "z_m", file, line)?,
            step: integer(record, 3, "step", line)?,
            pressure: finite_field(record, 5, "contact_pressure_pa", file, line)?,
            slip: finite_field(record, 6, "slip_m", file, line)?,
            line,
        };
        finite_field(record, 4, "crank_deg", file, line)?;
        if entry.pressure < 0.0 {
            return Err(ElasticDataError::line(
                file,
                line,
                format!(
                    "contact_pressure_pa must be non-negative, got {}",
                    entry.pressure
                ),
            ));
        }
        entries.push(entry);
    }
    entries.sort_by_key(|e| (e.node, e.step, e.line));
    if let Some(w) = entries
        .windows(2)
        .find(|w| (w[0].node, w[0].step) == (w[1].node, w[1].step))
    {
        return Err(ElasticDataError::line(
            file,
            w[1].line,
            format!(
                "node {} at step {} repeats line {}",
                w[1].node, w[1].step, w[0].line
            ),
        ));
    }
    let mut nodes = Vec::new();
    for set in entries.chunk_by(|a, b| a.node == b.node) {
        // The node's position is that of its first line in the file.
        let first = set.iter().min_by_key(|e| e.line).unwrap_or(&set[0]);
        if let Some(moved) = set.iter().find(|e| {
            (e.theta_deg - first.theta_deg).abs() > POSITION_TOLERANCE
                || (e.z_m - first.z_m).abs() > POSITION_TOLERANCE
        }) {
            return Err(ElasticDataError::line(
                file,
                moved.line,
                format!(
                    "node {} moved: its position differs from line {}",
                    moved.node, first.line
                ),
            ));
        }
        nodes.push(FrettingNode {
            node: first.node,
            theta_deg: first.theta_deg,
            z_m: first.z_m,
            wear_m: set
                .iter()
                .map(|e| archard_depth(k_g, e.pressure, e.slip))
                .sum(),
            max_slip_m: set.iter().map(|e| e.slip.abs()).fold(0.0, f64::max),
            steps: u32::try_from(set.len()).unwrap_or(u32::MAX),
        });
    }
    let mut steps: Vec<u64> = entries.iter().map(|e| e.step).collect();
    steps.sort_unstable();
    steps.dedup();
    Ok(Fretting {
        nodes,
        steps: steps.len(),
        coefficient: k_g,
    })
}

/// One line of a history.
struct Entry {
    node: u64,
    theta_deg: f64,
    z_m: f64,
    step: u64,
    pressure: f64,
    slip: f64,
    line: usize,
}

/// Reads the fretting history of `input`, for a run: the error as the
/// message of the key `damage.fretting_history`.
///
/// # Errors
/// [`crate::solve::SolveError::Input`].
pub fn fretting_of(
    input: Option<&FrettingInput>,
) -> Result<Option<Fretting>, crate::solve::SolveError> {
    input
        .map(read_fretting)
        .transpose()
        .map_err(|e| crate::solve::SolveError::Input {
            key: "damage.fretting_history".into(),
            message: e.to_string(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m\n";

    fn message(body: &str) -> String {
        parse_fretting(&format!("{HEADER}{body}"), "f.csv", 1e-18)
            .unwrap_err()
            .to_string()
    }

    /// Seed 001 units: k_g in mm²/N, p in MPa (N/mm²), Δs in mm give mm.
    /// Two nodes, three steps, by hand:
    /// node 1: 4.637e-12 mm²/N × (20 MPa × 0.002 mm + 35 MPa × 0.003 mm + 0 × 0.004 mm)
    ///       = 4.637e-12 × 0.145 mm = 6.72365e-13 mm = 6.72365e-16 m;
    /// node 2: 4.637e-12 × (10 × 0.001 + 5 × |−0.006| + 60 × 0.0005) mm
    ///       = 4.637e-12 × 0.07 mm = 3.2459e-13 mm = 3.2459e-16 m.
    #[test]
    fn fretting_wear_equals_the_hand_sum_in_seed_001_units() {
        let k_g = seed_001_k();
        let text = format!(
            "{HEADER}1,90,0.0,0,0,20e6,0.002e-3\n2,95,0.001,0,0,10e6,0.001e-3\n\
             # a comment\n1,90,0.0,1,30,35e6,0.003e-3\n2,95,0.001,1,30,5e6,-0.006e-3\n\
             2,95,0.001,2,60,60e6,0.0005e-3\n1,90,0.0,2,60,0,0.004e-3\n"
        );
        let f = parse_fretting(&text, "f.csv", k_g).unwrap();
        assert_eq!(f.steps, 3);
        let node1 = 4.637e-12 * (20.0 * 0.002 + 35.0 * 0.003 + 0.0 * 0.004) * 1e-3;
        let node2 = 4.637e-12 * (10.0 * 0.001 + 5.0 * 0.006 + 60.0 * 0.0005) * 1e-3;
        // Rounding only: a few ulps of the sums (1e-13 relative).
        assert!(
            (f.nodes[0].wear_m - node1).abs() <= 1e-13 * node1,
            "{:?}",
            f.nodes[0]
        );
        assert!(
            (f.nodes[1].wear_m - node2).abs() <= 1e-13 * node2,
            "{:?}",
            f.nodes[1]
        );
        assert!((node1 - 6.72365e-16).abs() < 1e-21);
        assert_eq!(f.max_wear().unwrap().node, 1);
        assert!((f.max_slip() - 0.006e-3).abs() < 1e-18);
        assert_eq!(f.nodes[1].steps, 3);
    }

    /// k_g = 4.637e-12 mm²/N in m²/N (1 mm² = 1e-6 m²), to rounding.
    fn seed_001_k() -> f64 {
        let k = bigend_formulations::archard::SEED_001_FRETTING_COEFFICIENT;
        assert!((k - 4.637e-12 * 1e-6).abs() <= 1e-15 * k);
        k
    }

    #[test]
    fn bad_histories_name_the_line() {
        assert!(message("").contains("no history lines"));
        assert!(
            message("1,90,0,0,0,-1,0\n")
                .contains("line 2: contact_pressure_pa must be non-negative")
        );
        assert!(
            message("1,90,0,0,0,1,0\n1,90,0,0,5,1,0\n")
                .contains("line 3: node 1 at step 0 repeats line 2")
        );
        assert!(message("1,90,0,0,0,1,0\n1,91,0,1,5,1,0\n").contains("line 3: node 1 moved"));
        assert!(message("x,90,0,0,0,1,0\n").contains("node `x` is not a non-negative integer"));
        assert!(message("1,90,0,0,0,1,nan\n").contains("slip_m `nan` is not finite"));
        assert!(message("1,90,0,0,0,1\n").contains("6 fields, expected 7"));
    }
}
