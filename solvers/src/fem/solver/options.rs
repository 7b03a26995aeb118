//! The numerical knobs of the FEM rung beyond the scene's `numerics`.

/// Numerical knobs of the FEM rung beyond the scene's `numerics`; the defaults are what every
/// front end runs, and `siloscope validate --fem KEY=VALUE` sets one by name (`FemOptions::KEYS`).
/// The measurements behind each default are in docs/validation.md (F2, F6, F8, F9).
#[derive(Debug, Clone, PartialEq)]
pub struct FemOptions {
    /// Flanagan–Belytschko hourglass stiffness coefficient κ, 0–1, typically 0.05–0.15 (default: 0.05).
    pub hourglass: f64,
    /// Stiffness-proportional damping during discharge, a fraction ξ of critical damping at each
    /// element's highest frequency, 0–1 (default: 0.1). It acts on the elastic strain rate (the
    /// stress rate after the return), not on plastic flow.
    pub stiffness_damping: f64,
    /// During discharge, the largest hourglass energy of an element as a fraction of its elastic
    /// energy, 0–1 (default: 0.1; docs/numerics.md §1.1: keep it under ~10 %).
    pub hourglass_energy_cap: f64,
    /// During discharge, the elements inside the free-fall arch of Oldal et al. (2012) over the
    /// open outlet carry no stress: grains there fall without contacts (default: true).
    pub free_fall_zone: bool,
    /// During discharge, an element whose density has fallen below this fraction of the bulk
    /// density carries no stress until it is compacted back — the disconnected state of granular
    /// matter below its loosest packing (Dunatunga & Kamrin 2015, JFM 779:483); 0 = off, 0–1
    /// (default: 0.8).
    pub disconnect_density_fraction: f64,
    /// Elements across the outlet radius on a flat floor (default: `None`, the resolution's own,
    /// raised to `discharge_outlet_elements` when the run discharges).
    pub outlet_elements: Option<usize>,
    /// When the run discharges a flat-floored silo, at least this many elements across the outlet
    /// radius, graded towards the rim (default: 4): one element across holds an element-scale arch
    /// over the outlet.
    pub discharge_outlet_elements: usize,
    /// When the run discharges a hopper, the height of the first element row over the outlet as a
    /// fraction of the outlet radius at most, (0, 1], graded upwards (default: 0.2): a first row much
    /// taller than the outlet holds an element-scale arch (a plate) over the emptied outlet row.
    pub discharge_hopper_first_row: f64,
    /// Linear and quadratic bulk viscosity coefficients b₁, b₂ ≥ 0 (default: (0.06, 1.2)).
    pub bulk_viscosity: (f64, f64),
    /// Whether the linear bulk viscosity also acts while an element expands, as Abaqus/Explicit
    /// applies its linear term to either sign of the volumetric strain rate (the quadratic one in
    /// compression only) (default: false, compression only; docs/validation.md F13).
    pub bulk_viscosity_in_expansion: bool,
    /// Time-step safety factor α on the stable step L_e / c (L_e = area / longest diagonal, bulk
    /// viscosity included), (0, 1], best within the 0.6–0.9 of docs/numerics.md §1.3 (default: `Some(0.8)`);
    /// `None` takes the scene's `time_step_fraction`, a DEM Rayleigh-step figure.
    pub safety: Option<f64>,
    /// Lagrangian steps between ALE remaps during discharge, at most ten times this (default: 5).
    pub ale_interval: u64,
    /// A remap falls due once the fastest node of the solid has moved this fraction of the bottom
    /// row height, 0–1 (default: 0.03; 0.15 saves under 5 % of the wall time at −3 % rate).
    pub ale_fraction: f64,
    /// Kinetic/elastic energy ratio under which a filling layer has settled, > 0 (default: 1e-3).
    pub layer_ke_ratio: f64,
    /// Kinetic/elastic energy ratio under which the storage has settled, > 0 (default: 1e-4).
    pub storage_ke_ratio: f64,
    /// Equivalent plastic strain beyond which the flow is isochoric, the material's dilation
    /// cut-off (`DruckerPragerMaterial::dilation_cutoff_strain`; default: ∞, off — for a strongly
    /// dilatant bulk only).
    pub dilation_cutoff_strain: f64,
    /// Window over which the velocity field is averaged for the flow channel, s, > 0 (default: 2).
    pub fcb_window_s: f64,
    /// The discharge gives up after this much simulated time, s, > 0 (default: 3000).
    pub max_discharge_time_s: f64,
    /// Subcycling levels L: elements whose stable step is 2, 4, … 2^L times the smallest are
    /// updated that much less often (`solver::subcycle`), 0 = off, at most 6 over a flat floor
    /// and 2 over a hopper, off when a time step is requested (default: 3). The ALE remap comes at
    /// the end of a cycle.
    pub subcycle_levels: u8,
    /// On a flat floor refined for discharge, the heights between which the columns widen above
    /// the outlet (`Mesh::xi_top`), in outlet radii (default: `None`, no fan). On request only: a
    /// trade of accuracy for speed (`Some([8.0, 30.0])`: Edinburgh 1.5× faster, its wall pressure
    /// 5–7 % lower; docs/validation.md F9); a fan turns the tied columns off.
    pub fan_out: Option<[f64; 2]>,
    /// On a flat floor refined for discharge (no insert, no fan, subcycling on), the height above
    /// the outlet, in outlet radii, from which the narrow columns over the outlet are tied into
    /// blocks `tie_width` outlet elements wide (`solver::tied_columns`; default: `Some(10.0)`,
    /// `None` not tied): half the element updates on Edinburgh at the same pressures; from 5 radii
    /// the blocks sit in the converging flow (docs/validation.md F8).
    pub tie_columns_above: Option<f64>,
    /// Width of a block of tied columns, in outlet elements, ≥ 1 and at most the mesh's widest
    /// column (default: 8).
    pub tie_width: f64,
    /// The largest row height as a multiple of the largest column width (default: `None`, the
    /// resolution's `MeshSizes::dz_over_dr`, 2). On request only: 4 has 27 % fewer element updates
    /// and 4–5 % lower discharge pressures (docs/validation.md F9).
    pub row_aspect: Option<f64>,
    /// During discharge, an element of the Eulerian lower part whose cell below has emptied under
    /// this fraction of the bulk density carries no stress, 0 = off, 0–1 (default: 0.3): a
    /// cohesionless solid holds no cavity ceiling (Jenike), but a one-point element over an
    /// emptied cell can stand as a dome and jam the outlet (docs/validation.md F2). Off where the
    /// bulk's cohesion can hold an arch over the outlet (Jenike's B_c over the outlet diameter).
    pub ceiling_fraction: f64,
}

impl Default for FemOptions {
    fn default() -> Self {
        FemOptions {
            hourglass: 0.05,
            free_fall_zone: true,
            outlet_elements: None,
            discharge_outlet_elements: 4,
            discharge_hopper_first_row: 0.2,
            disconnect_density_fraction: 0.8,
            hourglass_energy_cap: 0.1,
            stiffness_damping: 0.1,
            bulk_viscosity: (0.06, 1.2),
            bulk_viscosity_in_expansion: false,
            safety: Some(0.8),
            ale_interval: 5,
            ale_fraction: 0.03,
            layer_ke_ratio: 1e-3,
            storage_ke_ratio: 1e-4,
            dilation_cutoff_strain: f64::INFINITY,
            fcb_window_s: 2.0,
            max_discharge_time_s: 3000.0,
            subcycle_levels: 3,
            fan_out: None,
            tie_columns_above: Some(10.0),
            tie_width: 8.0,
            row_aspect: None,
            ceiling_fraction: 0.3,
        }
    }
}

/// Why [`FemOptions::set`] refused an option; each names the key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FemOptionError {
    /// No option has this name.
    #[error("{key}: not a FEM option (known: {})", FemOptions::KEYS.join(", "))]
    UnknownKey {
        /// The name given.
        key: String,
    },
    /// The text is not a value of the option's kind.
    #[error("{key}: {value:?} is not {expected}")]
    BadValue {
        /// The option's name.
        key: String,
        /// The text given.
        value: String,
        /// What the option takes, in words (`a number`, `a whole number`, ...).
        expected: &'static str,
    },
    /// The value lies outside the option's documented range.
    #[error("{key}: {value} is outside {range}")]
    OutOfRange {
        /// The option's name.
        key: String,
        /// The value given, as text.
        value: String,
        /// The option's range, as text (`0–1`, `(0, ∞)`, ...).
        range: &'static str,
    },
}

impl FemOptions {
    /// The option names [`FemOptions::set`] takes, for a command line's help and errors.
    pub const KEYS: &'static [&'static str] = &[
        "hourglass",
        "stiffness_damping",
        "hourglass_energy_cap",
        "free_fall_zone",
        "disconnect_density_fraction",
        "outlet_elements",
        "discharge_outlet_elements",
        "discharge_hopper_first_row",
        "bulk_viscosity",
        "bulk_viscosity_in_expansion",
        "safety",
        "ale_interval",
        "ale_fraction",
        "layer_ke_ratio",
        "storage_ke_ratio",
        "dilation_cutoff_strain",
        "fcb_window_s",
        "max_discharge_time_s",
        "subcycle_levels",
        "fan_out",
        "tie_columns_above",
        "tie_width",
        "row_aspect",
        "ceiling_fraction",
    ];

    /// Sets the option named `key` (a field name above) from its text: a number within the
    /// option's documented range, `true`/`false`, `none` for an optional one, `A,B` for
    /// `bulk_viscosity` and `fan_out`; a one-line error names the key.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), FemOptionError> {
        let bad = |expected: &'static str| FemOptionError::BadValue {
            key: key.to_string(),
            value: value.to_string(),
            expected,
        };
        let out = |range: &'static str| FemOptionError::OutOfRange {
            key: key.to_string(),
            value: value.trim().to_string(),
            range,
        };
        let num = || value.trim().parse::<f64>().ok().filter(|x| !x.is_nan()).ok_or_else(|| bad("a number"));
        // a number in [lo, hi] (`open`: lo itself excluded), or the range's name in the error
        let within = |lo: f64, hi: f64, open: bool, range: &'static str| {
            let x = num()?;
            if x < lo || x > hi || (open && x == lo) { Err(out(range)) } else { Ok(x) }
        };
        let fraction = || within(0.0, 1.0, false, "0–1");
        let positive = || within(0.0, f64::INFINITY, true, "(0, ∞)");
        let count = || value.trim().parse::<usize>().map_err(|_| bad("a whole number"));
        let pair = |expected: &'static str| -> Result<[f64; 2], FemOptionError> {
            let (a, b) = value.split_once(',').ok_or_else(|| bad(expected))?;
            let p =
                |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| bad(expected));
            Ok([p(a)?, p(b)?])
        };
        let none = value.trim() == "none";
        match key {
            "hourglass" => self.hourglass = fraction()?,
            "stiffness_damping" => self.stiffness_damping = fraction()?,
            "hourglass_energy_cap" => self.hourglass_energy_cap = fraction()?,
            "free_fall_zone" => {
                self.free_fall_zone = value.trim().parse().map_err(|_| bad("true or false"))?
            }
            "disconnect_density_fraction" => self.disconnect_density_fraction = fraction()?,
            "outlet_elements" => self.outlet_elements = if none { None } else { Some(count()?.max(1)) },
            "discharge_outlet_elements" => self.discharge_outlet_elements = count()?.max(1),
            "discharge_hopper_first_row" => {
                self.discharge_hopper_first_row = within(0.0, 1.0, true, "(0, 1]")?
            }
            "bulk_viscosity" => {
                let [b1, b2] = pair("b1,b2 (two numbers)")?;
                if b1 < 0.0 || b2 < 0.0 {
                    return Err(out("b1, b2 ≥ 0"));
                }
                self.bulk_viscosity = (b1, b2);
            }
            "bulk_viscosity_in_expansion" => {
                self.bulk_viscosity_in_expansion = value.trim().parse().map_err(|_| bad("true or false"))?
            }
            "safety" => self.safety = if none { None } else { Some(within(0.0, 1.0, true, "(0, 1]")?) },
            "ale_interval" => self.ale_interval = count()?.max(1) as u64,
            "ale_fraction" => self.ale_fraction = within(0.0, 1.0, true, "(0, 1]")?,
            "layer_ke_ratio" => self.layer_ke_ratio = positive()?,
            "storage_ke_ratio" => self.storage_ke_ratio = positive()?,
            "dilation_cutoff_strain" => self.dilation_cutoff_strain = positive()?,
            "fcb_window_s" => self.fcb_window_s = positive()?,
            "max_discharge_time_s" => self.max_discharge_time_s = positive()?,
            "subcycle_levels" => self.subcycle_levels = count()?.min(8) as u8,
            "fan_out" => {
                self.fan_out = if none {
                    None
                } else {
                    let [lo, hi] = pair("A,B (outlet radii)")?;
                    if !(0.0 < lo && lo < hi) {
                        return Err(out("0 < A < B"));
                    }
                    Some([lo, hi])
                }
            }
            "tie_columns_above" => {
                self.tie_columns_above =
                    if none { None } else { Some(within(0.0, f64::INFINITY, false, "[0, ∞)")?) }
            }
            "tie_width" => self.tie_width = within(1.0, f64::INFINITY, false, "[1, ∞)")?,
            "row_aspect" => self.row_aspect = if none { None } else { Some(positive()?) },
            "ceiling_fraction" => self.ceiling_fraction = fraction()?,
            _ => return Err(FemOptionError::UnknownKey { key: key.to_string() }),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--fem KEY=VALUE` left three of the options out (`bulk_viscosity`, `layer_ke_ratio`,
    /// `storage_ke_ratio`): every field of `FemOptions` (read from its `Debug`) has its key.
    #[test]
    fn every_field_has_a_key() {
        let debug = format!("{:?}", FemOptions::default());
        let body = &debug[debug.find('{').unwrap() + 1..];
        let mut fields = Vec::new();
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in body.char_indices() {
            match c {
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => depth -= 1,
                ':' if depth == 0 => {
                    fields.push(body[start..i].trim().trim_start_matches(',').trim().to_string())
                }
                ',' if depth == 0 => start = i,
                _ => {}
            }
        }
        assert_eq!(fields.len(), FemOptions::KEYS.len(), "{fields:?}");
        for f in &fields {
            assert!(FemOptions::KEYS.contains(&f.as_str()), "{f}: no key");
        }
    }

    /// `--fem` took 7 for a fraction documented as 0–1: each option is held to its documented
    /// range and the error names the key and the range.
    #[test]
    fn a_value_outside_its_documented_range_is_refused() {
        let mut o = FemOptions::default();
        for (key, value) in [
            ("stiffness_damping", "7"),
            ("ale_fraction", "0"),
            ("safety", "1.5"),
            ("fcb_window_s", "-1"),
            ("tie_width", "0.5"),
            ("fan_out", "30,8"),
            ("bulk_viscosity", "0.06,-1"),
        ] {
            let e = o.set(key, value).unwrap_err();
            assert!(matches!(e, FemOptionError::OutOfRange { .. }), "{key}={value}: {e}");
            assert!(e.to_string().starts_with(&format!("{key}: ")), "{e}");
        }
        assert_eq!(o, FemOptions::default(), "a refused value changes nothing");
        assert_eq!(
            o.set("stiffness_damping", "7").unwrap_err().to_string(),
            "stiffness_damping: 7 is outside 0–1"
        );
    }

    /// Every listed key is accepted with a value of its kind, and changes the options.
    #[test]
    fn every_listed_option_can_be_set_and_an_unknown_one_is_named() {
        for key in FemOptions::KEYS {
            let value = match *key {
                "free_fall_zone" => "false",
                "bulk_viscosity_in_expansion" => "true",
                "fan_out" => "8,30",
                "bulk_viscosity" => "0.1,1.5",
                "subcycle_levels" => "2",
                "tie_width" | "fcb_window_s" | "max_discharge_time_s" | "dilation_cutoff_strain" => "7",
                "tie_columns_above" | "row_aspect" | "outlet_elements" | "discharge_outlet_elements" => "7",
                "ale_interval" => "7",
                _ => "0.55",
            };
            let mut o = FemOptions::default();
            o.set(key, value).unwrap_or_else(|e| panic!("{e}"));
            assert_ne!(o, FemOptions::default(), "{key}");
        }
        let mut o = FemOptions::default();
        let unknown = o.set("hourglas", "1").unwrap_err();
        assert_eq!(unknown, FemOptionError::UnknownKey { key: "hourglas".into() });
        assert!(
            unknown.to_string().starts_with("hourglas: not a FEM option (known: hourglass, "),
            "{unknown}"
        );
        assert!(o.set("hourglass", "much").unwrap_err().to_string().contains("not a number"));
    }
}
