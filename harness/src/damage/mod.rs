//! Damage of a run: the laws of `model.damage` observing a cycle's
//! committed steps, their maps and figures, and the fretting wear of an
//! imported shell-back history ([`fretting`]).
//!
//! The case's laws are one compile-time law each
//! ([`bigend_formulations::CavitationDamageIndex`],
//! [`bigend_formulations::ArchardWear`], or the tuple of both); the run-time
//! choice is one `match` per committed step in [`DamageRun`], outside the
//! film's loops. The maps are cleared at the start of every cycle, so they
//! hold the last (periodic) cycle; the laws' own state (the vapour volume
//! before a step) runs on across cycles.
//!
//! Where maxima sit: the shell angle and axial position of the node, and
//! the shell (`PHYSICS.md` §1: the rod shell spans −90°…90°, the cap shell
//! 90°…270°; a node exactly on a split line belongs to the shell it starts,
//! rod at 270°, cap at 90°).

pub mod fretting;

use bigend_formulations::{ArchardWear, CavitationDamageIndex};
use bigend_kernel::damage::{CommittedStep, DamageLaw as Law, StepObserver};
use serde::Serialize;

use crate::case::{DamageInput, DamageLaw};
use fretting::Fretting;

/// One law with its maps and state, owned.
#[derive(Debug)]
pub struct Owned<D> {
    law: D,
    maps: Vec<f64>,
    state: Vec<f64>,
}

impl<D: Law<f64>> Owned<D> {
    fn new(law: D, nodes: usize) -> Self {
        Self {
            law,
            maps: vec![0.0; D::MAPS * nodes],
            state: vec![0.0; D::STATE * nodes],
        }
    }

    fn maps(&self) -> Vec<DamageMap> {
        let n = self.maps.len() / D::MAPS.max(1);
        (0..D::MAPS)
            .filter_map(|m| {
                let info = self.law.map_info(m)?;
                Some(DamageMap {
                    name: info.name,
                    values: self.maps[m * n..(m + 1) * n].to_vec(),
                })
            })
            .collect()
    }
}

impl<D: Law<f64>> StepObserver<f64> for Owned<D> {
    fn start(&mut self, initial: &CommittedStep<'_, f64>) {
        self.law.start(initial, &mut self.state);
    }

    fn commit(&mut self, step: &CommittedStep<'_, f64>) {
        self.law.accumulate(step, &mut self.maps, &mut self.state);
    }
}

type Cdi = CavitationDamageIndex<f64>;
type Archard = ArchardWear<f64>;

/// The damage laws of a cycle run, chosen from the case.
#[derive(Debug)]
pub enum DamageRun {
    /// No law.
    None,
    /// The cavitation damage index.
    Cdi(Owned<Cdi>),
    /// Archard wear of the running surface.
    Archard(Owned<Archard>),
    /// Both.
    Both(Owned<(Cdi, Archard)>),
}

/// `$body` with `$o` bound to the law of every arm of a [`DamageRun`] but `None`.
macro_rules! each_law {
    ($run:expr, $o:ident => $body:expr, $none:expr) => {
        match $run {
            DamageRun::None => $none,
            DamageRun::Cdi($o) => $body,
            DamageRun::Archard($o) => $body,
            DamageRun::Both($o) => $body,
        }
    };
}

impl DamageRun {
    /// The laws of `input` on `nodes` film nodes.
    pub fn new(input: &DamageInput, nodes: usize) -> Self {
        let cdi = CavitationDamageIndex {
            threshold: input.vapour_threshold,
        };
        let archard = ArchardWear {
            coefficient: input.wear_coefficient,
        };
        match (input.has(DamageLaw::Cdi), input.has(DamageLaw::Archard)) {
            (false, false) => Self::None,
            (true, false) => Self::Cdi(Owned::new(cdi, nodes)),
            (false, true) => Self::Archard(Owned::new(archard, nodes)),
            (true, true) => Self::Both(Owned::new((cdi, archard), nodes)),
        }
    }

    /// Sets every map to zero (the laws' state is kept): a new cycle starts.
    pub fn clear_maps(&mut self) {
        each_law!(self, o => o.maps.fill(0.0), ());
    }

    /// The maps as they are.
    pub fn maps(&self) -> Vec<DamageMap> {
        each_law!(self, o => o.maps(), Vec::new())
    }
}

impl StepObserver<f64> for DamageRun {
    fn start(&mut self, initial: &CommittedStep<'_, f64>) {
        each_law!(self, o => o.start(initial), ());
    }

    fn commit(&mut self, step: &CommittedStep<'_, f64>) {
        each_law!(self, o => o.commit(step), ());
    }
}

/// Name of the Archard wear map of the running surface.
pub const WEAR_MAP: &str = "wear_m";
/// Name of the worn depth fed back into the bore (`cycle.wear_update`).
pub const WORN_MAP: &str = "worn_m";

/// One damage map on the film grid (axial fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct DamageMap {
    /// Column name (`cdi_m3_per_s`, `collapse_events`, `wear_m`).
    pub name: &'static str,
    /// One value per node.
    pub values: Vec<f64>,
}

/// The shell a shell angle (degrees) lies on (module docs).
pub fn shell_of(theta_deg: f64) -> &'static str {
    let t = theta_deg.rem_euclid(360.0);
    if (90.0..270.0).contains(&t) {
        "cap"
    } else {
        "rod"
    }
}

/// Relative difference below which two map values tie ([`MapGrid`]'s peaks).
pub const TIE: f64 = 1e-9;

/// The largest value of a map and where it sits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Shell angle, degrees.
    pub angle_deg: f64,
    /// Axial position, m.
    pub z_m: f64,
    /// `"rod"` or `"cap"`.
    pub shell: &'static str,
}

/// The node positions of the maps: shell angles of the node columns (degrees) and axial positions of the rows (m).
#[derive(Debug, Clone, Copy)]
pub struct MapGrid<'a> {
    /// Shell angle of each node column, degrees.
    pub theta_deg: &'a [f64],
    /// Axial position of each node row, m.
    pub z_m: &'a [f64],
}

impl MapGrid<'_> {
    /// Shell angle and axial position of node `k`.
    pub fn at(&self, k: usize) -> (f64, f64) {
        let nz = self.z_m.len();
        (self.theta_deg[k / nz], self.z_m[k % nz])
    }

    /// The largest positive value of `values` on the nodes `keep` accepts,
    /// `None` when there is none. Values within [`TIE`] (relative) of each
    /// other are ties, which go to the first node (θ, then z ascending): a
    /// map symmetric about the mid-plane then reports one place whatever
    /// its rounding.
    fn peak(&self, values: &[f64], keep: impl Fn(&str) -> bool) -> Option<Peak> {
        let mut best: Option<Peak> = None;
        for (k, &v) in values.iter().enumerate() {
            let (angle_deg, z_m) = self.at(k);
            let shell = shell_of(angle_deg);
            if v > 0.0 && keep(shell) && best.is_none_or(|b| v > b.value * (1.0 + TIE)) {
                best = Some(Peak {
                    value: v,
                    angle_deg,
                    z_m,
                    shell,
                });
            }
        }
        best
    }
}

/// The damage figures of `summary.json` (each present only when its law ran).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct DamageSummary {
    /// The damage laws that ran (`model.damage`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub damage: Vec<&'static str>,
    /// Largest CDI of a node over the last cycle, m³/s (0 without events).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_max: Option<f64>,
    /// Its shell angle, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_max_angle_deg: Option<f64>,
    /// Its axial position, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_max_z_m: Option<f64>,
    /// Its shell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_max_shell: Option<&'static str>,
    /// The largest CDI on the rod shell and where it sits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_rod_shell: Option<Peak>,
    /// The largest CDI on the cap shell and where it sits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdi_cap_shell: Option<Peak>,
    /// Vapour collapse events over all nodes in the last cycle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collapse_events: Option<u64>,
    /// Largest Archard wear depth of the running surface over the last cycle, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wear_max_m: Option<f64>,
    /// Its shell angle, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wear_max_angle_deg: Option<f64>,
    /// Its axial position, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wear_max_z_m: Option<f64>,
    /// Largest worn depth fed back into the bore (`cycle.wear_update`), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub worn_max_m: Option<f64>,
    /// Wear updates of the bore made.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wear_updates: Option<u32>,
    /// Largest fretting wear depth of the shell back, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_wear_max_m: Option<f64>,
    /// Its node number in the history.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_max_node: Option<u64>,
    /// Its shell angle, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_max_angle_deg: Option<f64>,
    /// Its axial position, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_max_z_m: Option<f64>,
    /// Largest slip of any node at any step of the history, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_max_slip_m: Option<f64>,
    /// Steps (crank angles) of the history.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fretting_steps: Option<usize>,
}

impl DamageSummary {
    /// The figures of the maps `maps` on `grid`.
    pub fn new(input: &DamageInput, maps: &[DamageMap], grid: MapGrid<'_>) -> Self {
        let map = |name: &str| maps.iter().find(|m| m.name == name);
        let mut s = Self {
            damage: input.laws.iter().map(|l| l.name()).collect(),
            ..Self::default()
        };
        if let Some(cdi) = map("cdi_m3_per_s") {
            let peak = grid.peak(&cdi.values, |_| true);
            s.cdi_max = Some(peak.map_or(0.0, |p| p.value));
            s.cdi_max_angle_deg = peak.map(|p| p.angle_deg);
            s.cdi_max_z_m = peak.map(|p| p.z_m);
            s.cdi_max_shell = peak.map(|p| p.shell);
            s.cdi_rod_shell = grid.peak(&cdi.values, |shell| shell == "rod");
            s.cdi_cap_shell = grid.peak(&cdi.values, |shell| shell == "cap");
        }
        if let Some(events) = map("collapse_events") {
            // Counts are whole numbers held as f64.
            s.collapse_events = Some(events.values.iter().sum::<f64>() as u64);
        }
        if let Some(worn) = map(WORN_MAP) {
            s.worn_max_m = Some(worn.values.iter().copied().fold(0.0, f64::max));
        }
        if let Some(wear) = map(WEAR_MAP) {
            let peak = grid.peak(&wear.values, |_| true);
            s.wear_max_m = Some(peak.map_or(0.0, |p| p.value));
            s.wear_max_angle_deg = peak.map(|p| p.angle_deg);
            s.wear_max_z_m = peak.map(|p| p.z_m);
        }
        s
    }

    /// Adds the figures of the fretting wear `f`.
    pub fn add_fretting(&mut self, f: &Fretting) {
        let top = f.max_wear();
        self.fretting_wear_max_m = top.map(|n| n.wear_m);
        self.fretting_max_node = top.map(|n| n.node);
        self.fretting_max_angle_deg = top.map(|n| n.theta_deg);
        self.fretting_max_z_m = top.map(|n| n.z_m);
        self.fretting_max_slip_m = Some(f.max_slip());
        self.fretting_steps = Some(f.steps);
    }

    /// The lines of the `bigend run` table (label, value), empty without damage.
    pub fn lines(&self) -> Vec<(&'static str, String)> {
        let mut lines = Vec::new();
        if let Some(max) = self.cdi_max {
            let at = match (self.cdi_max_angle_deg, self.cdi_max_z_m, self.cdi_max_shell) {
                (Some(a), Some(z), Some(shell)) => {
                    format!(" at {a:.1}° shell, z = {:.2} mm ({shell} shell)", z * 1e3)
                }
                _ => " (no collapse event)".to_owned(),
            };
            lines.push((
                "cavitation damage index (max)",
                format!("{max:.4e} m³/s{at}"),
            ));
        }
        if let Some(events) = self.collapse_events {
            lines.push(("vapour collapse events", events.to_string()));
        }
        if let Some(max) = self.wear_max_m {
            let at = match (self.wear_max_angle_deg, self.wear_max_z_m) {
                (Some(a), Some(z)) => format!(" at {a:.1}° shell, z = {:.2} mm", z * 1e3),
                _ => " (no contact)".to_owned(),
            };
            lines.push(("Archard wear per cycle (max)", format!("{max:.4e} m{at}")));
        }
        if let (Some(max), Some(n)) = (self.worn_max_m, self.wear_updates) {
            lines.push((
                "worn depth fed back (max)",
                format!("{max:.4e} m after {n} wear updates"),
            ));
        }
        if let Some(max) = self.fretting_wear_max_m {
            lines.push((
                "fretting wear (max)",
                format!(
                    "{max:.4e} m at node {} over {} steps, max slip {:.4e} m",
                    self.fretting_max_node.unwrap_or(0),
                    self.fretting_steps.unwrap_or(0),
                    self.fretting_max_slip_m.unwrap_or(0.0)
                ),
            ));
        }
        lines
    }
}

/// Writes `damage.csv` to `dir`: per film node its shell angle, axial
/// position and shell, then each map (`cdi_m3_per_s` followed by
/// `cdi_normalised`, the index over its maximum, 0 everywhere without an
/// event).
///
/// # Errors
/// [`crate::error::Error::Write`].
pub fn write_damage_maps(
    dir: &std::path::Path,
    maps: &[DamageMap],
    grid: MapGrid<'_>,
) -> Result<std::path::PathBuf, crate::error::Error> {
    let path = dir.join("damage.csv");
    let mut columns: Vec<(&str, Vec<f64>)> = Vec::new();
    for m in maps {
        columns.push((m.name, m.values.clone()));
        if m.name == "cdi_m3_per_s" {
            let max = m.values.iter().copied().fold(0.0, f64::max);
            let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
            columns.push((
                "cdi_normalised",
                m.values.iter().map(|v| v * scale).collect(),
            ));
        }
    }
    let nodes = grid.theta_deg.len() * grid.z_m.len();
    crate::cycle_report::write_csv(&path, |w| {
        let mut header = vec!["theta_deg", "z_m", "shell"];
        header.extend(columns.iter().map(|(name, _)| *name));
        w.write_record(&header)?;
        for k in 0..nodes {
            let (theta, z) = grid.at(k);
            let mut record = vec![
                Cell::Number(theta),
                Cell::Number(z),
                Cell::Text(shell_of(theta)),
            ];
            record.extend(columns.iter().map(|(_, v)| Cell::Number(v[k])));
            w.serialize(&record)?;
        }
        Ok(())
    })?;
    Ok(path)
}

/// One field of a CSV record: numbers as the csv crate writes them
/// (shortest round-trip form).
#[derive(Serialize)]
#[serde(untagged)]
enum Cell<'a> {
    Number(f64),
    Text(&'a str),
}

/// Writes `fretting.csv` (one row per shell-back node of the history) to `dir`.
///
/// # Errors
/// [`crate::error::Error::Write`].
pub fn write_fretting(
    dir: &std::path::Path,
    fretting: &Fretting,
) -> Result<std::path::PathBuf, crate::error::Error> {
    let path = dir.join("fretting.csv");
    crate::cycle_report::write_csv(&path, |w| {
        fretting.nodes.iter().try_for_each(|n| w.serialize(n))
    })?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peaks_break_rounding_ties_towards_the_first_node() {
        let (theta, z) = ([0.0, 90.0, 180.0, 270.0], [-1e-3, 0.0, 1e-3]);
        let grid = MapGrid {
            theta_deg: &theta,
            z_m: &z,
        };
        let mut values = vec![0.0; 12];
        // A mirror pair at 180° whose upper node is larger by rounding.
        values[6] = 2.0;
        values[8] = 2.0 * (1.0 + 1e-12);
        values[1] = 1.0;
        let peak = grid.peak(&values, |_| true).unwrap();
        assert_eq!(
            (peak.angle_deg, peak.z_m, peak.shell),
            (180.0, -1e-3, "cap")
        );
        assert_eq!(peak.value, 2.0);
        let rod = grid.peak(&values, |s| s == "rod").unwrap();
        assert_eq!((rod.angle_deg, rod.z_m, rod.value), (0.0, 0.0, 1.0));
        // A real maximum wins.
        values[10] = 2.1;
        assert_eq!(grid.peak(&values, |_| true).unwrap().angle_deg, 270.0);
        assert_eq!(shell_of(90.0), "cap");
        assert_eq!(shell_of(270.0), "rod");
        assert_eq!(shell_of(-45.0), "rod");
        assert!(grid.peak(&[0.0; 12], |_| true).is_none());
    }
}
