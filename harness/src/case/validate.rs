//! Validation of the raw tables into a `Case`: the header, `[bearing]`,
//! `[lubricant]`, `[grid]`, `[model]`, `[solver]`, `[steady]` and
//! `[[supply]]` (`[surface]` is validated in `surface`, the cycle tables
//! `[engine]`, `[load]` and `[cycle]` in `cycle`).

use std::path::Path;

use bigend_kernel::grid::{AxialBoundary, MIN_AXIAL, MIN_CIRCUMFERENTIAL};
use bigend_kernel::supply::MAX_SUPPLIES;

use super::Case;
use super::checks::{count, finite, in_range, non_negative, positive, required};
use super::cycle::validate_cycle;
use super::damage::validate_damage;
use super::elastic::{ElasticInput, validate_elastic};
use super::files::DataFiles;
use super::input::{
    BearingInput, CaseKind, GridSize, MAX_AXIAL, MAX_CIRCUMFERENTIAL, Profile, SolverInput,
    SteadyInput, SteadyTarget, SupplyInput, SupplyKind, Thermal,
};
use super::issue::{CaseIssue, fmt_number};
use super::plugins::{
    Asperity, Cavitation, FlowFactorModel, Linear, Plugin, parse_couette, parse_elastic_coupling,
    parse_pair_function,
};
use super::raw::{RawBearing, RawCase, RawSteady, RawSupply};
use super::surface::validate_surface;

/// A name usable as a folder name: letters, digits, `.`, `_`, `-`, not `.`/`..`.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
}

/// Validates `raw`; the data files of a cycle case are read from `files`,
/// relative to `dir`.
pub(super) fn validate(
    raw: RawCase,
    also: &[Plugin],
    dir: &Path,
    files: &dyn DataFiles,
) -> Result<Case, CaseIssue> {
    let header = raw.case.ok_or_else(|| CaseIssue::missing_table("case"))?;
    let name = required("case.name", header.name)?;
    if !valid_name(&name) {
        return Err(CaseIssue::new(
            "case.name",
            format!(
                "must be a non-empty name of letters, digits, '.', '_' or '-' (it names the output folder), got {name:?}"
            ),
        ));
    }
    let kind = match required("case.kind", header.kind)?.as_str() {
        "steady" => CaseKind::Steady,
        "cycle" => CaseKind::Cycle,
        other => {
            return Err(CaseIssue::new(
                "case.kind",
                format!("kind {other:?} is not supported yet (supported: steady, cycle)"),
            ));
        }
    };

    let raw_bearing = raw
        .bearing
        .ok_or_else(|| CaseIssue::missing_table("bearing"))?;
    let bore_shape = raw_bearing.profile.as_ref().and_then(|p| p.shape.clone());
    let bearing = validate_bearing(raw_bearing)?;

    let lubricant = raw
        .lubricant
        .ok_or_else(|| CaseIssue::missing_table("lubricant"))?;
    let viscosity = positive(
        "lubricant.viscosity",
        required("lubricant.viscosity", lubricant.viscosity)?,
    )?;

    let grid = raw.grid.ok_or_else(|| CaseIssue::missing_table("grid"))?;
    let grid = GridSize {
        circumferential: count(
            "grid.circumferential",
            required("grid.circumferential", grid.circumferential)?,
            MIN_CIRCUMFERENTIAL,
            MAX_CIRCUMFERENTIAL,
        )?,
        axial: count(
            "grid.axial",
            required("grid.axial", grid.axial)?,
            MIN_AXIAL,
            MAX_AXIAL,
        )?,
    };

    let model = raw.model.ok_or_else(|| CaseIssue::missing_table("model"))?;
    let name_c = required("model.cavitation", model.cavitation)?;
    let cavitation = Cavitation::parse(&name_c)
        .map_err(|message| CaseIssue::new("model.cavitation", message))?;
    let asperity = match model.asperity {
        None => Asperity::None,
        Some(name) => {
            Asperity::parse(&name).map_err(|message| CaseIssue::new("model.asperity", message))?
        }
    };
    let damage_laws = model.damage;
    let flow_factors = match model.flow_factors {
        None => FlowFactorModel::None,
        Some(name) => FlowFactorModel::parse(&name)
            .map_err(|message| CaseIssue::new("model.flow_factors", message))?,
    };
    let own = [
        Plugin::Asperity(asperity),
        Plugin::FlowFactors(flow_factors),
    ];
    let surface = validate_surface(raw.surface, own, also)?;

    let mut solver = SolverInput::default();
    if let Some(s) = raw.solver {
        if let Some(t) = s.tolerance {
            solver.tolerance = positive("solver.tolerance", t)?;
        }
        if let Some(t) = s.load_tolerance {
            solver.load_tolerance = positive("solver.load_tolerance", t)?;
        }
        if let Some(t) = s.elastic_tolerance {
            solver.elastic_tolerance = positive("solver.elastic_tolerance", t)?;
        }
        if let Some(gib) = s.memory_limit_gib {
            solver.memory_limit_gib = positive("solver.memory_limit_gib", gib)?;
        }
        if let Some(name) = s.couette {
            solver.couette = parse_couette(&name)
                .map_err(|message| CaseIssue::new("solver.couette", message))?;
        }
        if let Some(name) = s.linear {
            solver.linear =
                Linear::parse(&name).map_err(|message| CaseIssue::new("solver.linear", message))?;
        }
        if let Some(name) = s.pair_function {
            solver.pair_function = parse_pair_function(&name)
                .map_err(|message| CaseIssue::new("solver.pair_function", message))?;
        }
        if let Some(name) = s.elastic_coupling {
            solver.elastic_coupling = parse_elastic_coupling(&name)
                .map_err(|message| CaseIssue::new("solver.elastic_coupling", message))?;
        }
        if let Some(m) = s.max_iterations {
            solver.max_iterations = u32::try_from(m).ok().filter(|&m| m >= 1).ok_or_else(|| {
                CaseIssue::new(
                    "solver.max_iterations",
                    format!("must be between 1 and {}, got {m}", u32::MAX),
                )
            })?;
        }
    }

    let raw_supplies = raw.supply.unwrap_or_default();
    if raw_supplies.len() > MAX_SUPPLIES {
        return Err(CaseIssue::new(
            "supply",
            format!(
                "at most {MAX_SUPPLIES} supply regions, got {}",
                raw_supplies.len()
            ),
        ));
    }
    let supplies = raw_supplies
        .into_iter()
        .enumerate()
        .map(|(i, s)| validate_supply(i, s, bearing.length, kind))
        .collect::<Result<Vec<_>, _>>()?;

    let only_for = |table: &str, k: CaseKind| {
        CaseIssue::new(
            table,
            format!("only applies to case.kind = \"{}\"", k.name()),
        )
    };
    let (steady, cycle) = match kind {
        CaseKind::Steady => {
            for (table, given) in [
                ("engine", raw.engine.is_some()),
                ("load", raw.load.is_some()),
                ("cycle", raw.cycle.is_some()),
            ] {
                if given {
                    return Err(only_for(table, CaseKind::Cycle));
                }
            }
            let steady = validate_steady(raw.steady.ok_or_else(|| {
                CaseIssue::new("steady", "missing required table (case.kind = \"steady\")")
            })?)?;
            (Some(steady), None)
        }
        CaseKind::Cycle => {
            if raw.steady.is_some() {
                return Err(CaseIssue::new(
                    "steady",
                    "only applies to case.kind = \"steady\" (a cycle case takes its speed and \
                     load from [engine] and [load])",
                ));
            }
            let crankpin_hole = supplies
                .iter()
                .position(|s| matches!(s.kind, SupplyKind::CrankpinHole { .. }));
            let cycle = validate_cycle(raw.engine, raw.load, raw.cycle, crankpin_hole, dir, files)?;
            (None, Some(cycle))
        }
    };
    // PHYSICS.md §2: without a flooded supply the steady film drains (edge
    // flow at ambient pressure 0 only leaves the film).
    let fed_by_edges =
        bearing.axial_boundary == AxialBoundary::Ambient && bearing.ambient_pressure > 0.0;
    if supplies.is_empty() && !fed_by_edges {
        return Err(CaseIssue::new(
            "supply",
            format!(
                "a {} case needs at least one [[supply]] region (without one the film drains), \
                 unless the edges are at bearing.ambient_pressure > 0",
                kind.name()
            ),
        ));
    }

    let elastic = validate_elastic(raw.elastic, bearing.length, dir)?;
    if let ElasticInput::Import {
        inertia_loads: Some(_),
        ..
    } = elastic
        && kind == CaseKind::Steady
    {
        return Err(CaseIssue::new(
            "elastic.inertia_loads",
            "only applies to case.kind = \"cycle\" (the loads are given per crank angle)",
        ));
    }
    let damage = validate_damage(damage_laws, raw.damage, kind, asperity, dir)?;
    if cycle.as_ref().is_some_and(|c| c.wear_update.is_some())
        && !damage.has(super::damage::DamageLaw::Archard)
    {
        return Err(CaseIssue::new(
            "cycle.wear_update",
            "feeds the Archard wear back into the bore: it needs \"archard\" in model.damage",
        ));
    }
    Ok(Case {
        name,
        kind,
        damage,
        bore_shape: bore_shape.map(|s| dir.join(s)),
        elastic,
        bearing,
        viscosity,
        grid,
        cavitation,
        asperity,
        flow_factors,
        surface,
        solver,
        steady,
        cycle,
        supplies,
    })
}

fn validate_bearing(b: RawBearing) -> Result<BearingInput, CaseIssue> {
    let diameter = positive(
        "bearing.diameter",
        required("bearing.diameter", b.diameter)?,
    )?;
    let length = positive("bearing.length", required("bearing.length", b.length)?)?;
    let radial_clearance = positive(
        "bearing.radial_clearance",
        required("bearing.radial_clearance", b.radial_clearance)?,
    )?;
    if radial_clearance >= 0.5 * diameter {
        return Err(CaseIssue::new(
            "bearing.radial_clearance",
            format!(
                "must be smaller than the bore radius {}, got {}",
                fmt_number(0.5 * diameter),
                fmt_number(radial_clearance)
            ),
        ));
    }
    let axial_boundary = match b.axial_boundary.as_deref() {
        None | Some("ambient") => AxialBoundary::Ambient,
        Some("sealed") => AxialBoundary::Sealed,
        Some(other) => {
            return Err(CaseIssue::new(
                "bearing.axial_boundary",
                format!("unknown axial boundary {other:?} (known: ambient, sealed)"),
            ));
        }
    };
    let ambient_pressure = non_negative(
        "bearing.ambient_pressure",
        b.ambient_pressure.unwrap_or(0.0),
    )?;
    let thermal = match b.thermal {
        None => None,
        Some(t) => {
            let k = |name: &str| format!("bearing.thermal.{name}");
            Some(Thermal {
                temperature_rise: finite(
                    &k("temperature_rise"),
                    required(&k("temperature_rise"), t.temperature_rise)?,
                )?,
                alpha_rod: non_negative(&k("alpha_rod"), required(&k("alpha_rod"), t.alpha_rod)?)?,
                alpha_pin: non_negative(&k("alpha_pin"), required(&k("alpha_pin"), t.alpha_pin)?)?,
            })
        }
    };
    let mut profile = Profile::default();
    if let Some(p) = b.profile {
        if let Some(v) = p.lemon_depth {
            profile.lemon_depth = non_negative("bearing.profile.lemon_depth", v)?;
        }
        if let Some(v) = p.lemon_angle_deg {
            profile.lemon_angle_deg = in_range("bearing.profile.lemon_angle_deg", v, 0.0..90.0)?;
        }
        if let Some(v) = p.crush_depth {
            profile.crush_depth = non_negative("bearing.profile.crush_depth", v)?;
        }
        if let Some(v) = p.crush_width {
            profile.crush_width = non_negative("bearing.profile.crush_width", v)?;
        }
        if profile.crush_depth > 0.0 && profile.crush_width <= 0.0 {
            return Err(CaseIssue::new(
                "bearing.profile.crush_width",
                format!(
                    "must be positive when crush_depth > 0, got {}",
                    fmt_number(profile.crush_width)
                ),
            ));
        }
    }
    let out = BearingInput {
        diameter,
        length,
        radial_clearance,
        axial_boundary,
        ambient_pressure,
        thermal,
        profile,
    };
    if thermal.is_some() {
        let c = out.operating_clearance();
        if !(c > 0.0 && c.is_finite()) {
            return Err(CaseIssue::new(
                "bearing.thermal",
                format!(
                    "the thermal change closes the clearance (operating clearance {} m)",
                    fmt_number(c)
                ),
            ));
        }
    }
    Ok(out)
}

fn validate_steady(s: RawSteady) -> Result<SteadyInput, CaseIssue> {
    let speed_rpm = finite(
        "steady.speed_rpm",
        required("steady.speed_rpm", s.speed_rpm)?,
    )?;
    let target = match (s.eccentricity_ratio, s.load_n) {
        (Some(_), Some(_)) => {
            return Err(CaseIssue::new(
                "steady.load_n",
                "cannot be given together with steady.eccentricity_ratio (prescribe either the position or the load)",
            ));
        }
        (None, None) => {
            return Err(CaseIssue::new(
                "steady",
                "needs exactly one of eccentricity_ratio (prescribed position) and load_n (prescribed load)",
            ));
        }
        (Some(eps), None) => {
            let key = "steady.eccentricity_ratio";
            let eps = non_negative(key, eps)?;
            if eps >= 1.0 {
                return Err(CaseIssue::new(
                    key,
                    format!(
                        "must be less than 1 (at 1 the journal touches the bore), got {}",
                        fmt_number(eps)
                    ),
                ));
            }
            let angle_deg = finite(
                "steady.eccentricity_angle_deg",
                s.eccentricity_angle_deg.unwrap_or(0.0),
            )?;
            SteadyTarget::Position {
                eccentricity_ratio: eps,
                angle_deg,
            }
        }
        (None, Some(load)) => {
            if s.eccentricity_angle_deg.is_some() {
                return Err(CaseIssue::new(
                    "steady.eccentricity_angle_deg",
                    "only applies with steady.eccentricity_ratio (with load_n the position is solved for)",
                ));
            }
            let key = "steady.load_n";
            let [wx, wy] = <[f64; 2]>::try_from(load.as_slice()).map_err(|_| {
                CaseIssue::new(
                    key,
                    format!(
                        "must be an array of two numbers [W_x, W_y] in N, got {} values",
                        load.len()
                    ),
                )
            })?;
            let wx = finite("steady.load_n[0]", wx)?;
            let wy = finite("steady.load_n[1]", wy)?;
            if wx == 0.0 && wy == 0.0 {
                return Err(CaseIssue::new(key, "must not be zero"));
            }
            if speed_rpm == 0.0 {
                return Err(CaseIssue::new(
                    "steady.speed_rpm",
                    "must not be zero with a prescribed load (a steady film without motion carries no load)",
                ));
            }
            SteadyTarget::Load { load_n: [wx, wy] }
        }
    };
    Ok(SteadyInput { speed_rpm, target })
}

fn validate_supply(
    i: usize,
    s: RawSupply,
    length: f64,
    case_kind: CaseKind,
) -> Result<SupplyInput, CaseIssue> {
    let k = |name: &str| format!("supply[{i}].{name}");
    let kind_name = required(&k("kind"), s.kind)?;
    let angle_deg = finite(&k("angle_deg"), required(&k("angle_deg"), s.angle_deg)?)?;
    let pressure = non_negative(&k("pressure"), s.pressure.unwrap_or(0.0))?;
    let hole = || -> Result<(f64, f64), CaseIssue> {
        let diameter = positive(&k("diameter"), required(&k("diameter"), s.diameter)?)?;
        let z = finite(&k("z"), s.z.unwrap_or(0.0))?;
        if z.abs() + 0.5 * diameter > 0.5 * length {
            return Err(CaseIssue::new(
                k("z"),
                format!(
                    "the hole must lie on the bearing, |z| + diameter/2 <= length/2 = {}, got \
                     |z| + diameter/2 = {}",
                    fmt_number(0.5 * length),
                    fmt_number(z.abs() + 0.5 * diameter)
                ),
            ));
        }
        Ok((z, diameter))
    };
    let kind = match kind_name.as_str() {
        "axial-groove" => {
            for (name, v) in [("z", s.z), ("diameter", s.diameter)] {
                if v.is_some() {
                    return Err(CaseIssue::new(
                        k(name),
                        "only applies to kind = \"hole\" or \"crankpin-hole\" (an axial groove \
                         spans the full length)",
                    ));
                }
            }
            SupplyKind::AxialGroove
        }
        "hole" => {
            let (z, diameter) = hole()?;
            SupplyKind::Hole { z, diameter }
        }
        "crankpin-hole" => {
            if case_kind != CaseKind::Cycle {
                return Err(CaseIssue::new(
                    k("kind"),
                    "a crankpin hole only applies to case.kind = \"cycle\" (it moves with the \
                     crank angle)",
                ));
            }
            let (z, diameter) = hole()?;
            SupplyKind::CrankpinHole { z, diameter }
        }
        other => {
            return Err(CaseIssue::new(
                k("kind"),
                format!("unknown supply kind {other:?} (known: axial-groove, hole, crankpin-hole)"),
            ));
        }
    };
    Ok(SupplyInput {
        kind,
        angle_deg,
        pressure,
    })
}

#[cfg(test)]
mod tests;
