use std::time::Duration;
use siloscope_solvers::engine::{RunOptions, Solver, Stage};
use siloscope_solvers::fem::FemSolver;
use siloscope_solvers::scene::{Resolution, resolve_preset};
fn main() {
    let scene = resolve_preset("edinburgh-flat").unwrap();
    let mut f = FemSolver::new(&scene, &RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 0.1 }).unwrap();
    while f.stage() != Stage::Discharge { f.advance(Duration::from_millis(100)); }
    for _ in 0..400 {
        f.advance(Duration::from_millis(50));
        let s = f.snapshot();
        let mut worst = (0.0, 0, 0, [0.0; 2]);
        for j in 0..90 {
            let row = f.node_row(j);
            if row.is_empty() { break; }
            for (i, (x, v)) in row.iter().enumerate() {
                let sp = (v[0] * v[0] + v[1] * v[1]).sqrt();
                if sp > worst.0 { worst = (sp, i, j, *x); }
            }
        }
        println!("t {:.2} out {:.2} dt {:.2e} max speed {:.3} at node ({},{}) x {:?} rho0 {:?}", s.time_s, s.metrics["mass_out_kg"], s.time_step_s, worst.0, worst.1, worst.2, worst.3, f.density_row(0).iter().take(4).map(|x| x.round()).collect::<Vec<_>>());
        if f.finished() { break; }
    }
}
