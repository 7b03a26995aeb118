//! The analytic rung's report: the JSON object of `siloscope analytic --json` (its key names are a
//! stable interface for scripts; tests/analytic_cli.rs and tests/presets.rs read them) and a
//! readable text table (kPa, m).

use serde_json::{Value, json};

use super::profile::{AnalyticModel, Region, WallPoint};

const KPA: f64 = 1e-3;

/// Rounds to 4 significant decimals of kPa so the JSON stays readable.
fn kpa(p: f64) -> Value {
    if p.is_finite() { json!((p * KPA * 1e4).round() / 1e4) } else { Value::Null }
}

fn point_json(name: Option<&str>, p: &WallPoint) -> Value {
    let janssen = p.janssen.map(|j| {
        json!({
            "p_hf_kpa": kpa(j.p_hf),
            "p_wf_kpa": kpa(j.p_wf),
            "p_vf_kpa": kpa(j.p_vf),
            "n_zsk_kn_m": kpa(j.n_zsk),
            "p_hf_discharge_kpa": kpa(p.janssen_discharge_p_hf.unwrap_or(f64::NAN)),
        })
    });
    let mut v = json!({
        "z_m": (p.z * 1e4).round() / 1e4,
        "region": p.region,
        "janssen": janssen,
        "en1991": {
            "p_fill_kpa": kpa(p.en_fill),
            "p_discharge_kpa": kpa(p.en_discharge),
            "p_fill_friction_kpa": kpa(p.en_fill_friction),
            "p_discharge_friction_kpa": kpa(p.en_discharge_friction),
            "p_v_kpa": kpa(p.p_v),
        },
        "kinematic_discharge_kpa": kpa(p.kinematic_discharge),
    });
    if let Some(w) = p.wall_stress {
        v["wall_stress_mpa"] = json!({
            "hoop": if w.hoop.is_finite() { json!(w.hoop * 1e-6) } else { Value::Null },
            "axial": if w.axial.is_finite() { json!(w.axial * 1e-6) } else { Value::Null },
        });
    }
    if let Some(n) = name {
        v["name"] = json!(n);
    }
    v
}

impl AnalyticModel {
    /// The JSON object printed by `siloscope analytic --json`.
    pub fn to_json(&self, grid_points: usize) -> Value {
        let s = &self.scene;
        let g = &s.geometry;
        let levels: Vec<Value> =
            s.levels.iter().map(|l| point_json(Some(&l.name), &self.at(l.z_m))).collect();
        let grid: Vec<Value> =
            self.grid_heights(grid_points).into_iter().map(|z| point_json(None, &self.at(z))).collect();
        let hopper = self.hopper.map(|h| {
            json!({
                "class": h.class.name(),
                "half_angle_deg": h.beta_deg,
                "apex_to_transition_m": h.h_h,
                "p_vft_kpa": kpa(h.p_vft),
                "filling": {"F": h.filling.f, "n": h.filling.n, "mu": h.filling.mu},
                "discharge": {"F": h.discharge.f, "n": h.discharge.n, "mu": h.discharge.mu,
                              "epsilon_deg": if h.discharge.epsilon_deg.is_finite() { json!(h.discharge.epsilon_deg) } else { Value::Null }},
            })
        });
        let patch = self.patch.map(|p| {
            json!({"c_pf": p.c_pf, "c_pe": p.c_pe, "zone_height_m": p.zone_height,
                   "p_pf_kpa": kpa(p.p_pf), "p_pe_kpa": kpa(p.p_pe),
                   "f_pf_kn": p.f_pf * 1e-3, "f_pe_kn": p.f_pe * 1e-3})
        });
        json!({
            "preset": s.name,
            "description": s.description,
            "source": s.source,
            "geometry": {
                "diameter_m": g.diameter(),
                "transition_z_m": g.transition_z(),
                "surface_z_m": g.surface_z(),
                "outlet_diameter_m": g.outlet_diameter(),
            },
            "slenderness": {"hc_over_dc": self.hc_over_dc, "class": self.slenderness.name(),
                            "c_h": self.factors.c_h, "c_w": self.factors.c_w},
            "janssen_constants": {"K": self.k, "mu": self.mu, "z_o_m": self.z_o, "p_ho_kpa": kpa(self.p_ho),
                                  "gamma_kn_m3": self.gamma * 1e-3},
            "hopper": hopper,
            "levels": levels,
            "grid": grid,
            "flow_pattern": self.flow_pattern.name(),
            "jenike_critical_half_angle_deg": self.critical_half_angle_deg,
            "discharge_rate_kg_s": {"beverloo": self.beverloo_kg_s, "oldal": self.oldal_kg_s,
                                    "rose_tanaka_factor": self.rose_tanaka},
            "drucker_prager": {"match": "plane strain with dilation", "beta_deg": self.drucker_prager.beta_deg,
                               "d_kpa": kpa(self.drucker_prager.d)},
            "patch_loads": patch,
            "kinematic_flow_channel": {"b_m": self.kinematic_b, "rcv": s.numerics.rcv,
                                       "effective_transition_m": self.effective_transition},
            "warnings": self.warnings,
            "stored_solid": super::load_case_report::stored_solid_json(s),
            "load_cases": super::load_case_report::load_cases_json(s, &self.grid_heights(grid_points)),
        })
    }

    /// The readable table printed by `siloscope analytic`.
    pub fn to_table(&self, grid_points: usize) -> String {
        use std::fmt::Write;
        let s = &self.scene;
        let mut o = String::new();
        self.write_figures(&mut o);
        let header = format!(
            "{:<6} {:>7} {:<9} {:>9} {:>9} {:>9} {:>11} {:>13}",
            "level", "z [m]", "region", "p_hf Jan", "p_vf Jan", "p_wf Jan", "EN fill", "EN discharge"
        );
        let row = |o: &mut String, name: &str, p: &WallPoint| {
            let region = match p.region {
                Region::Hopper => "hopper",
                Region::Cylinder => "cylinder",
                Region::AboveSolid => "above",
            };
            let (h, v, w) = match p.janssen {
                Some(j) => (
                    format!("{:9.3}", j.p_hf * KPA),
                    format!("{:9.3}", j.p_vf * KPA),
                    format!("{:9.3}", j.p_wf * KPA),
                ),
                None => ("        —".into(), "        —".into(), "        —".into()),
            };
            let _ = writeln!(
                o,
                "{:<6} {:>7.3} {:<9} {} {} {} {:>11.3} {:>13.3}",
                name,
                p.z,
                region,
                h,
                v,
                w,
                p.en_fill * KPA,
                p.en_discharge * KPA
            );
        };
        if !s.levels.is_empty() {
            let _ = writeln!(o, "\nat the measurement levels (pressures in kPa):");
            let _ = writeln!(o, "{header}");
            for l in &s.levels {
                row(&mut o, &l.name, &self.at(l.z_m));
            }
        }
        let _ = writeln!(o, "\non a height grid (pressures in kPa):");
        let _ = writeln!(o, "{header}");
        for z in self.grid_heights(grid_points) {
            row(&mut o, "", &self.at(z));
        }
        super::load_case_report::write_load_cases(&mut o, s);
        for w in &self.warnings {
            let _ = writeln!(o, "warning: {w}");
        }
        o
    }

    /// The table's head: the scene, the silo's sizes, the EN 1991-4 and Janssen parameters, the
    /// hopper's, the flow pattern and the rates, the Drucker–Prager match and the patch loads.
    fn write_figures(&self, o: &mut String) {
        use std::fmt::Write;
        let s = &self.scene;
        let g = &s.geometry;
        let _ = writeln!(o, "{} — {}", s.name, s.description);
        if !s.source.is_empty() {
            let _ = writeln!(o, "source: {}", s.source);
        }
        let _ = writeln!(
            o,
            "silo: D {:.3} m, transition at {:.3} m, solid surface at {:.3} m, outlet {:.3} m  (heights above the outlet plane)",
            g.diameter(),
            g.transition_z(),
            g.surface_z(),
            g.outlet_diameter()
        );
        let _ = writeln!(
            o,
            "EN 1991-4: h_c/d_c = {:.2} ({}), C_h = {:.3}, C_w = {:.3};  Janssen: K = {:.3}, μ = {:.3}, z_o = {:.3} m, p_ho = {:.3} kPa",
            self.hc_over_dc,
            self.slenderness.name(),
            self.factors.c_h,
            self.factors.c_w,
            self.k,
            self.mu,
            self.z_o,
            self.p_ho * KPA
        );
        if let Some(h) = &self.hopper {
            let _ = writeln!(
                o,
                "hopper: β = {:.1}°, {}, p_vft = {:.3} kPa, F_f = {:.3} (n {:.3}), F_e = {:.3} (n {:.3})",
                h.beta_deg,
                h.class.name(),
                h.p_vft * KPA,
                h.filling.f,
                h.filling.n,
                h.discharge.f,
                h.discharge.n
            );
        }
        let _ = writeln!(
            o,
            "flow pattern: {} (Jenike θ_c = {:.1}°);  discharge rate: Beverloo {:.3} kg/s (Rose–Tanaka ×{:.3}), Oldal {:.3} kg/s",
            self.flow_pattern.name(),
            self.critical_half_angle_deg,
            self.beverloo_kg_s,
            self.rose_tanaka,
            self.oldal_kg_s
        );
        let _ = writeln!(
            o,
            "Drucker–Prager (plane-strain match, ψ = {}°): β = {:.2}°, d = {:.4} kPa",
            s.bulk.dilation_angle_deg,
            self.drucker_prager.beta_deg,
            self.drucker_prager.d * KPA
        );
        if let Some(p) = &self.patch {
            let _ = writeln!(
                o,
                "patch loads (design action, shown apart): C_pf = {:.3}, C_pe = {:.3}, s = {:.3} m, p_pf = {:.3} kPa, p_pe = {:.3} kPa",
                p.c_pf,
                p.c_pe,
                p.zone_height,
                p.p_pf * KPA,
                p.p_pe * KPA
            );
        }
    }
}
