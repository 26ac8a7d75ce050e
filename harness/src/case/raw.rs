//! Raw tables: what serde reads. Every key is optional here so that missing
//! keys are reported by `validate` with their full key path.

use serde::Deserialize;

use super::damage::{RawDamage, RawDamageLaws};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a case file")]
pub(super) struct RawCase {
    pub(super) case: Option<RawHeader>,
    pub(super) bearing: Option<RawBearing>,
    pub(super) lubricant: Option<RawLubricant>,
    pub(super) grid: Option<RawGrid>,
    pub(super) model: Option<RawModel>,
    pub(super) surface: Option<RawSurface>,
    pub(super) solver: Option<RawSolver>,
    pub(super) steady: Option<RawSteady>,
    pub(super) engine: Option<RawEngine>,
    pub(super) load: Option<RawLoad>,
    pub(super) cycle: Option<RawCycle>,
    pub(super) supply: Option<Vec<RawSupply>>,
    pub(super) elastic: Option<RawElastic>,
    pub(super) damage: Option<RawDamage>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawElastic {
    pub(super) model: Option<String>,
    pub(super) liner_thickness: Option<f64>,
    pub(super) liner_modulus: Option<f64>,
    pub(super) liner_poisson: Option<f64>,
    pub(super) modulus: Option<f64>,
    pub(super) ring_thickness: Option<f64>,
    pub(super) ring_width: Option<f64>,
    pub(super) ring_orders: Option<i64>,
    pub(super) matrix: Option<String>,
    pub(super) nodes: Option<String>,
    pub(super) modes: Option<i64>,
    pub(super) energy: Option<f64>,
    pub(super) full: Option<bool>,
    pub(super) inertia_loads: Option<String>,
}

impl RawElastic {
    /// Every key but `model`, with whether it is given.
    pub(super) fn given(&self) -> [(&'static str, bool); 13] {
        [
            ("liner_thickness", self.liner_thickness.is_some()),
            ("liner_modulus", self.liner_modulus.is_some()),
            ("liner_poisson", self.liner_poisson.is_some()),
            ("modulus", self.modulus.is_some()),
            ("ring_thickness", self.ring_thickness.is_some()),
            ("ring_width", self.ring_width.is_some()),
            ("ring_orders", self.ring_orders.is_some()),
            ("matrix", self.matrix.is_some()),
            ("nodes", self.nodes.is_some()),
            ("modes", self.modes.is_some()),
            ("energy", self.energy.is_some()),
            ("full", self.full.is_some()),
            ("inertia_loads", self.inertia_loads.is_some()),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawHeader {
    pub(super) name: Option<String>,
    pub(super) kind: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawBearing {
    pub(super) diameter: Option<f64>,
    pub(super) length: Option<f64>,
    pub(super) radial_clearance: Option<f64>,
    pub(super) axial_boundary: Option<String>,
    pub(super) ambient_pressure: Option<f64>,
    pub(super) thermal: Option<RawThermal>,
    pub(super) profile: Option<RawProfile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawThermal {
    pub(super) temperature_rise: Option<f64>,
    pub(super) alpha_rod: Option<f64>,
    pub(super) alpha_pin: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawProfile {
    pub(super) lemon_depth: Option<f64>,
    pub(super) lemon_angle_deg: Option<f64>,
    pub(super) crush_depth: Option<f64>,
    pub(super) crush_width: Option<f64>,
    pub(super) shape: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawLubricant {
    pub(super) viscosity: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawGrid {
    pub(super) circumferential: Option<i64>,
    pub(super) axial: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawModel {
    pub(super) cavitation: Option<String>,
    pub(super) asperity: Option<String>,
    pub(super) flow_factors: Option<String>,
    pub(super) damage: Option<RawDamageLaws>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawSurface {
    pub(super) roughness: Option<f64>,
    pub(super) asperity_radius: Option<f64>,
    pub(super) asperity_density: Option<f64>,
    pub(super) roughness_parameter: Option<f64>,
    pub(super) pattern_ratio: Option<f64>,
    pub(super) rough_surface: Option<String>,
    pub(super) elastic_modulus_journal: Option<f64>,
    pub(super) poisson_ratio_journal: Option<f64>,
    pub(super) elastic_modulus_bore: Option<f64>,
    pub(super) poisson_ratio_bore: Option<f64>,
    pub(super) f52: Option<String>,
    pub(super) contact_threshold: Option<f64>,
    pub(super) contact_stiffness: Option<f64>,
    pub(super) boundary_friction: Option<f64>,
    pub(super) cavitated_shear: Option<String>,
}

impl RawSurface {
    /// Whether the key `name` (a [`SURFACE_KEYS`] name) is given.
    pub(super) fn has(&self, name: &str) -> bool {
        match name {
            "roughness" => self.roughness.is_some(),
            "asperity_radius" => self.asperity_radius.is_some(),
            "asperity_density" => self.asperity_density.is_some(),
            "roughness_parameter" => self.roughness_parameter.is_some(),
            "pattern_ratio" => self.pattern_ratio.is_some(),
            "rough_surface" => self.rough_surface.is_some(),
            "elastic_modulus_journal" => self.elastic_modulus_journal.is_some(),
            "poisson_ratio_journal" => self.poisson_ratio_journal.is_some(),
            "elastic_modulus_bore" => self.elastic_modulus_bore.is_some(),
            "poisson_ratio_bore" => self.poisson_ratio_bore.is_some(),
            "f52" => self.f52.is_some(),
            "contact_threshold" => self.contact_threshold.is_some(),
            "contact_stiffness" => self.contact_stiffness.is_some(),
            "boundary_friction" => self.boundary_friction.is_some(),
            "cavitated_shear" => self.cavitated_shear.is_some(),
            _ => false,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawSolver {
    pub(super) tolerance: Option<f64>,
    pub(super) max_iterations: Option<i64>,
    pub(super) load_tolerance: Option<f64>,
    pub(super) elastic_tolerance: Option<f64>,
    pub(super) couette: Option<String>,
    pub(super) linear: Option<String>,
    pub(super) pair_function: Option<String>,
    pub(super) elastic_coupling: Option<String>,
    pub(super) memory_limit_gib: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawSteady {
    pub(super) speed_rpm: Option<f64>,
    pub(super) eccentricity_ratio: Option<f64>,
    pub(super) eccentricity_angle_deg: Option<f64>,
    pub(super) load_n: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawEngine {
    pub(super) speed_rpm: Option<f64>,
    pub(super) crank_radius: Option<f64>,
    pub(super) rod_length: Option<f64>,
    pub(super) piston_diameter: Option<f64>,
    pub(super) reciprocating_mass: Option<f64>,
    pub(super) rotating_mass: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawLoad {
    pub(super) cylinder_pressure: Option<String>,
    pub(super) diagram: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawCycle {
    pub(super) step_deg: Option<f64>,
    pub(super) integrator: Option<String>,
    pub(super) periodicity_tolerance: Option<f64>,
    pub(super) max_cycles: Option<i64>,
    pub(super) max_step_halvings: Option<i64>,
    pub(super) wear_update: Option<RawWearUpdate>,
    pub(super) void_map_crank_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawWearUpdate {
    pub(super) updates: Option<i64>,
    pub(super) cycles_per_update: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub(super) struct RawSupply {
    pub(super) kind: Option<String>,
    pub(super) angle_deg: Option<f64>,
    pub(super) pressure: Option<f64>,
    pub(super) z: Option<f64>,
    pub(super) diameter: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::SURFACE_KEYS;

    /// [`RawSurface::has`] knows every key of [`SURFACE_KEYS`] (else the
    /// applicability check would skip it).
    #[test]
    fn surface_keys_are_known() {
        for &(name, _) in SURFACE_KEYS {
            let raw: RawSurface = toml::from_str(&format!("{name} = 1.0"))
                .or_else(|_| toml::from_str(&format!("{name} = \"x\"")))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(raw.has(name), "{name}");
        }
    }
}
