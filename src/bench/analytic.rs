//! The bench's analytic rows: worked examples computed by hand (to three significant figures: a
//! rounding error up to 0.25 % is the reference's own), and evaluations of the whole wall profile
//! per second on a few presets. They always run, whatever `--only` says.

use std::time::Instant;

use siloscope_solvers::analytic::{AnalyticModel, discharge_rate, janssen};
use siloscope_solvers::scene::resolve_preset;

use super::row::Row;

/// A formula evaluated once against its hand calculation.
struct WorkedExample {
    /// The row's label.
    name: &'static str,
    /// The formula on the example's data.
    compute: fn() -> f64,
    /// The hand calculation, to three significant figures.
    reference: f64,
    /// What the note calls the value (`None`: the unit alone says it).
    quantity: Option<&'static str>,
    /// The value's unit.
    unit: &'static str,
}

/// The worked examples, in the table's order.
const WORKED_EXAMPLES: [WorkedExample; 2] = [
    // J1: d_c 4 m, γ 9 kN/m³, K 0.54, μ 0.4, z 10 m → p_hf 19.9 kPa
    WorkedExample {
        name: "analytic worked example J1 (Janssen)",
        compute: || janssen::janssen(1.0, 9.0, 0.54, 0.4, 10.0).p_hf,
        reference: 19.9,
        quantity: Some("p_hf"),
        unit: "kPa",
    },
    // B1: Beverloo, ρ_b 1600 kg/m³, D_0 0.10 m, d 2 mm, C 0.58, k 1.5 → 8.52 kg/s
    WorkedExample {
        name: "analytic worked example B1 (Beverloo)",
        compute: || discharge_rate::beverloo(0.58, 1600.0, 0.10, 1.5, 0.002),
        reference: 8.52,
        quantity: None,
        unit: "kg/s",
    },
];

/// The presets whose 101-point wall profile is timed; the profile is its own reference.
const PROFILE_PRESETS: [&str; 2] = ["edinburgh-flat", "leon-wheat"];

/// Evaluations of the whole profile per timed row.
const PROFILE_REPEATS: usize = 2000;

/// The analytic rows: each worked example against its hand calculation, then each profile's speed.
pub fn rows() -> Vec<Row> {
    let mut rows = Vec::new();
    for ex in &WORKED_EXAMPLES {
        let start = Instant::now();
        let v = std::hint::black_box((ex.compute)());
        let t = start.elapsed().as_secs_f64();
        rows.push(Row {
            label: ex.name.into(),
            wall_s: t,
            steps: 1,
            work_per_s: None,
            error: Some((v / ex.reference - 1.0).abs()),
            reference: "hand calculation, 3 significant figures".into(),
            note: match ex.quantity {
                Some(q) => format!("{q} {v:.3} {} vs {}", ex.unit, ex.reference),
                None => format!("{v:.3} {} vs {}", ex.unit, ex.reference),
            },
        });
    }
    for name in PROFILE_PRESETS {
        let Ok(scene) = resolve_preset(name) else { continue };
        let model = AnalyticModel::new(&scene);
        let heights = model.grid_heights(101);
        let n = PROFILE_REPEATS;
        let start = Instant::now();
        let mut sink = 0.0;
        for _ in 0..n {
            for &z in &heights {
                sink += model.at(z).en_fill;
            }
        }
        let wall = start.elapsed().as_secs_f64();
        std::hint::black_box(sink);
        rows.push(Row {
            label: format!("analytic {name} 101-point profile"),
            wall_s: wall / n as f64,
            steps: 1,
            work_per_s: Some(n as f64 * heights.len() as f64 / wall),
            error: None,
            reference: "is the reference".into(),
            note: "points per second in the work column".into(),
        });
    }
    rows
}
