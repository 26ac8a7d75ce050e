//! `model.damage` and the `[damage]` table: which damage laws observe a
//! cycle run (`PHYSICS.md` §6, [`bigend_kernel::damage`]) and their
//! parameters, validated; a fretting history is read when the case runs
//! ([`crate::damage::fretting`]).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::checks::{non_negative, positive};
use super::input::CaseKind;
use super::issue::CaseIssue;
use super::plugins::Asperity;
use bigend_formulations::archard::SEED_001_FRETTING_COEFFICIENT;

/// Names of `model.damage`.
pub const DAMAGE_LAWS: &str = "cdi, archard";

/// One damage law of `model.damage`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DamageLaw {
    /// Cavitation damage index (seed 000).
    Cdi,
    /// Archard wear of the running surface (seed 001).
    Archard,
}

impl DamageLaw {
    /// Name in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cdi => "cdi",
            Self::Archard => "archard",
        }
    }

    /// The law named `name`, if any.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "cdi" => Some(Self::Cdi),
            "archard" => Some(Self::Archard),
            _ => None,
        }
    }
}

/// `model.damage` as written: one name or a list.
#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "a damage law name or a list of names")]
pub(super) enum RawDamageLaws {
    One(String),
    Many(Vec<String>),
}

/// The raw `[damage]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawDamage {
    pub(super) wear_coefficient: Option<f64>,
    pub(super) vapour_threshold: Option<f64>,
    pub(super) fretting_history: Option<String>,
    pub(super) fretting_coefficient: Option<f64>,
}

/// The validated damage settings.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageInput {
    /// The laws observing the cycle, in the order given (no repeats).
    pub laws: Vec<DamageLaw>,
    /// Archard wear coefficient of the running surface `k`, m²/N.
    pub wear_coefficient: f64,
    /// Void fraction above which a node holds vapour (CDI).
    pub vapour_threshold: f64,
    /// Fretting at the shell back from an imported history, if asked for.
    pub fretting: Option<FrettingInput>,
}

impl Default for DamageInput {
    fn default() -> Self {
        Self {
            laws: Vec::new(),
            wear_coefficient: SEED_001_FRETTING_COEFFICIENT,
            vapour_threshold: bigend_kernel::bearing::CAVITATED_THRESHOLD,
            fretting: None,
        }
    }
}

impl DamageInput {
    /// Whether law `law` runs.
    pub fn has(&self, law: DamageLaw) -> bool {
        self.laws.contains(&law)
    }
}

/// Fretting wear at the shell back (`damage.fretting_history`).
#[derive(Debug, Clone, PartialEq)]
pub struct FrettingInput {
    /// CSV `node,theta_deg,z_m,step,crank_deg,contact_pressure_pa,slip_m`.
    pub history: PathBuf,
    /// Wear coefficient `k_g`, m²/N.
    pub coefficient: f64,
}

/// Validates `model.damage` (`laws`) and `[damage]` (`raw`) of a case of
/// kind `kind` with asperity model `asperity`; files relative to `dir`.
pub(super) fn validate_damage(
    laws: Option<RawDamageLaws>,
    raw: Option<RawDamage>,
    kind: CaseKind,
    asperity: Asperity,
    dir: &Path,
) -> Result<DamageInput, CaseIssue> {
    let names = match laws {
        None => Vec::new(),
        Some(RawDamageLaws::One(name)) if name == "none" => Vec::new(),
        Some(RawDamageLaws::One(name)) => vec![name],
        Some(RawDamageLaws::Many(names)) => names,
    };
    let mut input = DamageInput::default();
    for name in &names {
        let law = DamageLaw::parse(name).ok_or_else(|| {
            CaseIssue::new(
                "model.damage",
                format!("unknown damage law {name:?} (choose from {DAMAGE_LAWS}, or \"none\")"),
            )
        })?;
        if input.has(law) {
            return Err(CaseIssue::new(
                "model.damage",
                format!("{name:?} is listed twice"),
            ));
        }
        input.laws.push(law);
    }
    if !input.laws.is_empty() && kind == CaseKind::Steady {
        return Err(CaseIssue::new(
            "model.damage",
            "damage laws observe the steps of an engine cycle: a steady case has none \
             (use case.kind = \"cycle\"; damage.fretting_history works in both)",
        ));
    }
    if input.has(DamageLaw::Archard) && asperity == Asperity::None {
        return Err(CaseIssue::new(
            "model.damage",
            "archard wear comes from asperity contact pressure: it needs model.asperity \
             (greenwood-tripp or linear), not \"none\"",
        ));
    }
    let Some(raw) = raw else {
        return Ok(input);
    };
    if let Some(k) = raw.wear_coefficient {
        if !input.has(DamageLaw::Archard) {
            return Err(CaseIssue::new(
                "damage.wear_coefficient",
                "only applies with \"archard\" in model.damage",
            ));
        }
        input.wear_coefficient = non_negative("damage.wear_coefficient", k)?;
    }
    if let Some(r) = raw.vapour_threshold {
        if !input.has(DamageLaw::Cdi) {
            return Err(CaseIssue::new(
                "damage.vapour_threshold",
                "only applies with \"cdi\" in model.damage",
            ));
        }
        let r = positive("damage.vapour_threshold", r)?;
        if r >= 1.0 {
            return Err(CaseIssue::new(
                "damage.vapour_threshold",
                format!("must be below 1 (a void fraction), got {r}"),
            ));
        }
        input.vapour_threshold = r;
    }
    match (raw.fretting_history, raw.fretting_coefficient) {
        (Some(file), k) => {
            input.fretting = Some(FrettingInput {
                history: dir.join(file),
                coefficient: match k {
                    Some(k) => non_negative("damage.fretting_coefficient", k)?,
                    None => SEED_001_FRETTING_COEFFICIENT,
                },
            });
        }
        (None, Some(_)) => {
            return Err(CaseIssue::new(
                "damage.fretting_coefficient",
                "only applies with damage.fretting_history",
            ));
        }
        (None, None) => {}
    }
    Ok(input)
}
