//! The stored solids of EN 1991-4 (2006) Annex E, Table E.1, as data (`solvers/data/
//! en1991-4-table-e1.toml`): per solid its unit weight's lower and upper value, angle of repose,
//! angle of internal friction, lateral pressure ratio and wall friction on the wall types D1–D3
//! (each mean with its conversion factor a), and the patch load factor C_op.
//!
//! A scene may name one (`bulk.solid = "maize"`, `bulk.wall_type = "D2"`): the loader then takes
//! every `[bulk]` value the file does not state from the table ([`fill_bulk`]); [`bulk_sources`]
//! says which value came from where.

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::{GRAVITY, Scene};

/// The table's text, read into [`stored_solids`] once.
const TABLE_E1: &str = include_str!("../../data/en1991-4-table-e1.toml");

/// A wall surface category, EN 1991-4 Table 4.1 (D4, corrugated, takes the solid's internal
/// friction instead and has no column in Table E.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WallType {
    /// Slippery: cold-rolled or polished stainless steel, polished aluminium, UHMW polyethylene.
    D1,
    /// Smooth: smooth mild carbon steel, milled stainless steel, galvanised or coated steel.
    D2,
    /// Rough: shot-blasted or weathered carbon steel, concrete.
    D3,
}

impl WallType {
    /// Every type, in the table's order.
    pub const ALL: [WallType; 3] = [WallType::D1, WallType::D2, WallType::D3];

    /// "D1", "D2" or "D3".
    pub fn name(self) -> &'static str {
        match self {
            WallType::D1 => "D1",
            WallType::D2 => "D2",
            WallType::D3 => "D3",
        }
    }
}

/// The wall type a scene gets when it names a solid and no wall type: D2, smooth steel, the
/// usual wall of a steel silo.
pub const DEFAULT_WALL_TYPE: WallType = WallType::D2;

/// One row of Table E.1 (units as the standard gives them: kN/m³ and degrees).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredSolid {
    /// The name a scene file uses (`bulk.solid`): lower case, words joined by `-`.
    pub key: String,
    /// The standard's name of the solid.
    pub name: String,
    /// Lower characteristic bulk unit weight γ_l, kN/m³.
    pub gamma_lower_kn_m3: f64,
    /// Upper characteristic bulk unit weight γ_u, kN/m³.
    pub gamma_upper_kn_m3: f64,
    /// Angle of repose φ_r, degrees.
    pub repose_angle_deg: f64,
    /// Mean angle of internal friction φ_im, degrees.
    pub friction_angle_deg: f64,
    /// Conversion factor a_φ of the angle of internal friction.
    pub a_phi: f64,
    /// Mean lateral pressure ratio K_m.
    pub k_mean: f64,
    /// Conversion factor a_K of the lateral pressure ratio.
    pub a_k: f64,
    /// Mean wall friction coefficient μ_m on a D1 (slippery) wall.
    pub mu_d1: f64,
    /// Mean wall friction coefficient μ_m on a D2 (smooth) wall.
    pub mu_d2: f64,
    /// Mean wall friction coefficient μ_m on a D3 (rough) wall.
    pub mu_d3: f64,
    /// Conversion factor a_μ of the wall friction.
    pub a_mu: f64,
    /// Patch load solid reference factor C_op.
    pub c_op: f64,
    /// A typical grain diameter, m, where the project's papers give one (not the standard's;
    /// Beverloo's rate needs it).
    #[serde(default)]
    pub grain_diameter_m: Option<f64>,
}

/// A property's mean and its characteristic lower and upper values (EN 1991-4 §4.2.3:
/// upper = a × mean, lower = mean / a).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounds {
    /// The lower characteristic value.
    pub lower: f64,
    /// The mean.
    pub mean: f64,
    /// The upper characteristic value.
    pub upper: f64,
}

impl Bounds {
    /// The bounds of a mean with its conversion factor a.
    pub fn of(mean: f64, a: f64) -> Bounds {
        Bounds { lower: mean / a, mean, upper: mean * a }
    }
}

impl StoredSolid {
    /// The mean wall friction coefficient on `wall`.
    pub fn wall_friction(&self, wall: WallType) -> f64 {
        match wall {
            WallType::D1 => self.mu_d1,
            WallType::D2 => self.mu_d2,
            WallType::D3 => self.mu_d3,
        }
    }

    /// The lateral pressure ratio's characteristic values (EN 1991-4 (4.1)–(4.2) with a_K).
    pub fn lateral_pressure_ratio(&self) -> Bounds {
        Bounds::of(self.k_mean, self.a_k)
    }

    /// The wall friction's characteristic values on `wall` (with a_μ).
    pub fn wall_friction_bounds(&self, wall: WallType) -> Bounds {
        Bounds::of(self.wall_friction(wall), self.a_mu)
    }

    /// The angle of internal friction's characteristic values, degrees (with a_φ).
    pub fn friction_angle(&self) -> Bounds {
        Bounds::of(self.friction_angle_deg, self.a_phi)
    }

    /// The unit weight the mean-value rungs run with, N/m³: the middle of the standard's range
    /// (the simulated rungs are compared with mean values; the load cases take γ_u).
    pub fn mean_unit_weight_n_m3(&self) -> f64 {
        500.0 * (self.gamma_lower_kn_m3 + self.gamma_upper_kn_m3)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    solid: Vec<StoredSolid>,
}

/// Every row of Table E.1, in the standard's order (the default material first).
pub fn stored_solids() -> &'static [StoredSolid] {
    static ROWS: OnceLock<Vec<StoredSolid>> = OnceLock::new();
    ROWS.get_or_init(|| {
        toml::from_str::<TableFile>(TABLE_E1).expect("the built-in Table E.1 is valid TOML").solid
    })
}

/// The row named `key` (its `key`, or its name in any case).
pub fn stored_solid(key: &str) -> Option<&'static StoredSolid> {
    stored_solids().iter().find(|s| s.key == key || s.name.eq_ignore_ascii_case(key))
}

/// Young's modulus a continuum gets from a stored solid when its file gives none, Pa: 5 MPa.
/// EN 1991-4 gives no stiffness; 5 MPa lies within the 2–36 MPa the three papers the presets
/// follow use (Wang, Lu & Ooi 2015, sand 2 MPa; Houhamdi et al. 2021, wheat 10.7 MPa; the corn
/// silo, maize 36 MPa), and the continuum's wall pressures at rest follow K through ν, not E
/// (docs/validation.md, "Stored solids").
pub const STORED_SOLID_YOUNGS_MODULUS_PA: f64 = 5.0e6;

/// Cohesion a continuum gets from a stored solid when its file gives none, Pa: 1 Pa, as Wang, Lu
/// & Ooi (2015) give their cohesionless sand, so that the Drucker–Prager cone's apex stays
/// regular.
pub const STORED_SOLID_COHESION_PA: f64 = 1.0;

/// Poisson's ratio whose elastic at-rest ratio K₀ = ν / (1 − ν) is `k`: ν = K / (1 + K).
pub fn poisson_ratio_for(k: f64) -> f64 {
    k / (1.0 + k)
}

/// Where a `[bulk]` value came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "from")]
pub enum BulkOrigin {
    /// The scene file states it.
    File,
    /// EN 1991-4 Table E.1's row for the solid (and the wall type, for a wall friction).
    Table {
        /// What the row gives, in words (e.g. "Maize, μ_m on D2").
        what: String,
    },
    /// A rule of the project's from the table's values.
    Rule {
        /// The rule, in words (e.g. "ν = K_m / (1 + K_m)").
        what: &'static str,
    },
}

/// One `[bulk]` value and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BulkSource {
    /// The field's name in `[bulk]`.
    pub field: &'static str,
    /// Its value, in the field's unit (N/m³, degrees, Pa, m or a ratio).
    pub value: f64,
    /// Where it came from.
    #[serde(flatten)]
    pub origin: BulkOrigin,
}

/// The `[bulk]` values a stored solid gives on `wall`, each with its origin, in the order a
/// summary lists them.
fn derived(solid: &StoredSolid, wall: WallType) -> Vec<(&'static str, f64, BulkOrigin)> {
    let table = |what: String| BulkOrigin::Table { what };
    let mu = solid.wall_friction(wall);
    let mu_what = || table(format!("{}, μ_m on {}", solid.name, wall.name()));
    let mut v = vec![
        (
            "unit_weight_n_m3",
            solid.mean_unit_weight_n_m3(),
            BulkOrigin::Rule { what: "γ = (γ_l + γ_u) / 2 of Table E.1" },
        ),
        ("friction_angle_deg", solid.friction_angle_deg, table(format!("{}, φ_im", solid.name))),
        ("lateral_pressure_ratio", solid.k_mean, table(format!("{}, K_m", solid.name))),
        ("wall_friction_filling", mu, mu_what()),
        ("wall_friction_discharge", mu, mu_what()),
        ("hopper_wall_friction", mu, mu_what()),
        ("repose_angle_deg", solid.repose_angle_deg, table(format!("{}, φ_r", solid.name))),
        ("patch_load_factor", solid.c_op, table(format!("{}, C_op", solid.name))),
        (
            "poisson_ratio",
            poisson_ratio_for(solid.k_mean),
            BulkOrigin::Rule { what: "ν = K_m / (1 + K_m), the elastic K₀ = ν / (1 − ν)" },
        ),
        (
            "youngs_modulus_pa",
            STORED_SOLID_YOUNGS_MODULUS_PA,
            BulkOrigin::Rule { what: "E = 5 MPa (the standard gives none)" },
        ),
        (
            "cohesion_pa",
            STORED_SOLID_COHESION_PA,
            BulkOrigin::Rule { what: "c = 1 Pa, a cohesionless solid with a regular Drucker–Prager apex" },
        ),
    ];
    if let Some(d) = solid.grain_diameter_m {
        v.push(("grain_diameter_m", d, BulkOrigin::Rule { what: "a typical grain of the solid's paper" }));
    }
    v
}

/// Solid fraction of a random packing of grains: the particles' density is the bulk's over it.
pub const PACKING_FRACTION: f64 = 0.6;

/// A `[particles]` table for a scene whose `[bulk]` names a stored solid and which has none: a
/// first guess for the DEM, not a calibrated material (`siloscope calibrate` measures what it
/// gives). Spheres of the bulk's grain diameter; their density the bulk's over a random
/// packing's solid fraction 0.6; the wheat papers' grain stiffness (G 358 MPa, ν 0.4, Houhamdi
/// et al. 2021) against steel walls (G 80 GPa, ν 0.3); between particles a restitution of 0.5
/// and a sliding friction tan φ_r (the angle the solid stands at), against the wall 0.6 and
/// the table's μ_m on the wall type; rolling friction 0.01 (EDEM's type A, as the classroom's).
pub fn first_guess_particles(bulk: &toml::Table) -> Option<toml::Table> {
    let solid = bulk.get("solid")?.as_str().and_then(stored_solid)?;
    let wall = bulk
        .get("wall_type")
        .and_then(|v| v.as_str())
        .and_then(|s| WallType::ALL.into_iter().find(|w| w.name() == s))
        .unwrap_or(DEFAULT_WALL_TYPE);
    let num = |k: &str| bulk.get(k).and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
    let rho_b = num("density_kg_m3").or_else(|| num("unit_weight_n_m3").map(|w| w / GRAVITY))?;
    let d = num("grain_diameter_m")?;
    let repose = num("repose_angle_deg").unwrap_or(solid.repose_angle_deg);
    let text = format!(
        "shape = {{ kind = \"sphere\", radius_m = {r} }}\n\
         density_kg_m3 = {rho}\nshear_modulus_pa = 3.58e8\npoisson_ratio = 0.4\n\
         wall_shear_modulus_pa = 8.0e10\nwall_poisson_ratio = 0.3\n\
         particle_particle = {{ restitution = 0.5, sliding_friction = {mu_pp}, rolling_friction = 0.01 }}\n\
         particle_wall = {{ restitution = 0.6, sliding_friction = {mu_pw}, rolling_friction = 0.01 }}\n\
         first_guess = \"a first guess from EN 1991-4 Table E.1's {name} (its bulk density and angle of repose), \
         not calibrated: siloscope calibrate measures what it gives\"\n",
        r = 0.5 * d,
        rho = rho_b / PACKING_FRACTION,
        mu_pp = repose.to_radians().tan(),
        mu_pw = solid.wall_friction(wall),
        name = solid.name,
    );
    text.parse::<toml::Table>().ok()
}

/// Why a `[bulk]` that names a solid cannot be filled: the field and what is wrong.
pub type FillError = (String, String);

/// Fills the `[bulk]` table of a scene file from its `solid` and `wall_type`: every value the
/// table gives that the file does not state (a stated `density_kg_m3` stands for the unit
/// weight). A `[bulk]` without `solid` is left alone. An unknown solid or wall type, or a wall
/// type without a solid, is refused naming its field.
pub fn fill_bulk(bulk: &mut toml::Table) -> Result<(), FillError> {
    let wall = match bulk.get("wall_type") {
        None => DEFAULT_WALL_TYPE,
        Some(v) => match v.as_str().and_then(|s| WallType::ALL.into_iter().find(|w| w.name() == s)) {
            Some(w) => w,
            None => {
                return Err((
                    "bulk.wall_type".into(),
                    "must be \"D1\", \"D2\" or \"D3\" (EN 1991-4 Table 4.1)".into(),
                ));
            }
        },
    };
    let Some(name) = bulk.get("solid") else {
        if bulk.contains_key("wall_type") {
            return Err((
                "bulk.wall_type".into(),
                "takes its wall friction from bulk.solid, which is missing".into(),
            ));
        }
        return Ok(());
    };
    let Some(solid) = name.as_str().and_then(stored_solid) else {
        let keys: Vec<&str> = stored_solids().iter().map(|s| s.key.as_str()).collect();
        return Err((
            "bulk.solid".into(),
            format!(
                "not a solid of EN 1991-4 Table E.1 (known: {}; `siloscope materials` lists them)",
                keys.join(", ")
            ),
        ));
    };
    if solid.grain_diameter_m.is_none() && !bulk.contains_key("grain_diameter_m") {
        return Err((
            "bulk.grain_diameter_m".into(),
            format!(
                "Table E.1 gives no grain size for {}: state it, m (Beverloo's rate needs it)",
                solid.name
            ),
        ));
    }
    let stated_weight = bulk.contains_key("unit_weight_n_m3") || bulk.contains_key("density_kg_m3");
    for (field, value, _) in derived(solid, wall) {
        if field == "unit_weight_n_m3" && stated_weight {
            continue;
        }
        bulk.entry(field).or_insert(toml::Value::Float(value));
    }
    Ok(())
}

/// Where each `[bulk]` value of a scene that names a solid came from: a value equal to what the
/// table gives is the table's (or its rule's), any other the file's; empty for a scene that
/// names no solid.
pub fn bulk_sources(scene: &Scene) -> Vec<BulkSource> {
    let b = &scene.bulk;
    let Some(solid) = b.solid.as_deref().and_then(stored_solid) else { return Vec::new() };
    let wall = b.wall_type.unwrap_or(DEFAULT_WALL_TYPE);
    let value = |field: &str| -> Option<f64> {
        Some(match field {
            "unit_weight_n_m3" => b.unit_weight(),
            "friction_angle_deg" => b.friction_angle_deg,
            "lateral_pressure_ratio" => b.lateral_pressure_ratio?,
            "wall_friction_filling" => b.wall_friction_filling,
            "wall_friction_discharge" => b.wall_friction_discharge,
            "hopper_wall_friction" => b.hopper_wall_friction?,
            "repose_angle_deg" => b.repose_angle_deg?,
            "patch_load_factor" => b.patch_load_factor?,
            "poisson_ratio" => b.poisson_ratio,
            "youngs_modulus_pa" => b.youngs_modulus_pa,
            "cohesion_pa" => b.cohesion_pa,
            "grain_diameter_m" => b.grain_diameter_m,
            _ => return None,
        })
    };
    let mut sources: Vec<BulkSource> = derived(solid, wall)
        .into_iter()
        .filter_map(|(field, table_value, origin)| {
            let v = value(field)?;
            let same = (v - table_value).abs() <= 1e-9 * table_value.abs().max(1.0)
                || (field == "unit_weight_n_m3"
                    && b.density_kg_m3.is_some_and(|r| (r * GRAVITY - table_value).abs() < 1e-6));
            Some(BulkSource { field, value: v, origin: if same { origin } else { BulkOrigin::File } })
        })
        .collect();
    if !sources.iter().any(|s| s.field == "grain_diameter_m") {
        sources.push(BulkSource {
            field: "grain_diameter_m",
            value: b.grain_diameter_m,
            origin: BulkOrigin::File,
        });
    }
    sources
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table as transcribed holds together: 25 rows, each with γ_l ≤ γ_u, the wall types
    /// ordered D1 < D2 < D3, φ_r ≥ φ_im, conversion factors from 1 to 1.5, and K_m within 0.025
    /// of the standard's own estimate 1.1 (1 − sin φ_im) (EN 1991-4 (4.7)) — except the default
    /// material, whose 0.50 is set on the safe side of its 35°. A transcription slip in any of
    /// these columns breaks one of them.
    #[test]
    fn table_e1_holds_together_row_by_row() {
        let rows = stored_solids();
        assert_eq!(rows.len(), 25);
        for s in rows {
            let n = &s.name;
            assert!(s.gamma_lower_kn_m3 > 0.0 && s.gamma_lower_kn_m3 <= s.gamma_upper_kn_m3, "{n}");
            assert!(s.mu_d1 < s.mu_d2 && s.mu_d2 < s.mu_d3, "{n}: wall types not ordered");
            assert!(s.repose_angle_deg >= s.friction_angle_deg, "{n}: φ_r below φ_im");
            for a in [s.a_phi, s.a_k, s.a_mu] {
                assert!((1.0..=1.5).contains(&a), "{n}: conversion factor {a}");
            }
            assert!((0.0..=2.0).contains(&s.c_op), "{n}");
            let estimate = 1.1 * (1.0 - s.friction_angle_deg.to_radians().sin());
            if s.key != "default" {
                assert!(
                    (s.k_mean - estimate).abs() <= 0.025,
                    "{n}: K_m {} against 1.1 (1 − sin φ_im) {estimate:.3}",
                    s.k_mean
                );
            }
            assert_eq!(stored_solid(&s.key), Some(s));
        }
        // C_op of wheat, sand and cement as the open implementations of docs/theory.md §1.4 give them
        for (key, c_op) in [("wheat", 0.5), ("sand", 0.4), ("cement", 0.5), ("maize", 0.9)] {
            assert_eq!(stored_solid(key).unwrap().c_op, c_op, "{key}");
        }
        assert_eq!(stored_solid("Coal, powdered").map(|s| s.key.as_str()), Some("coal-powdered"));
    }

    /// The characteristic values are the mean times and over its factor: maize K 0.53 × 1.14 =
    /// 0.6042 and 0.53 / 1.14 = 0.4649; μ on D2 0.36 × 1.24 = 0.4464, 0.36 / 1.24 = 0.2903.
    #[test]
    fn characteristic_values_are_the_mean_times_and_over_its_factor() {
        let m = stored_solid("maize").unwrap();
        let k = m.lateral_pressure_ratio();
        assert!((k.upper - 0.6042).abs() < 1e-12 && (k.lower - 0.53 / 1.14).abs() < 1e-12);
        let mu = m.wall_friction_bounds(WallType::D2);
        assert!((mu.upper - 0.4464).abs() < 1e-12 && (mu.lower - 0.36 / 1.24).abs() < 1e-12);
        assert!((m.mean_unit_weight_n_m3() - 7500.0).abs() < 1e-9);
        assert!((poisson_ratio_for(0.53) - 0.53 / 1.53).abs() < 1e-15);
    }
}
