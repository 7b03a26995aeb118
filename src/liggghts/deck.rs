//! The LIGGGHTS input deck of a scene: the particles, contact law, walls, time step and fill that
//! siloscope's DEM rung would run at the chosen level, as LIGGGHTS-PUBLIC 3.8 commands, with the
//! outputs `import` reads (`mass.txt`, `post/walls_*.vtk`, `settled.dump`) and VTK particle dumps.

use std::fmt::Write;

use serde::{Deserialize, Serialize};
use siloscope_solvers::dem::DemSetup;
use siloscope_solvers::dem::level;
use siloscope_solvers::dem::walls::WallKind;
use siloscope_solvers::scene::{GRAVITY, RollingModel, Scene};
use siloscope_solvers::solver::RunOptions;

use super::stl;

/// The deck's file name.
pub const DECK: &str = "in.siloscope";
/// What the import needs to know of the export, written beside the deck.
pub const META: &str = "siloscope-export.json";

/// Interval of the wall-stress dumps, s of simulated time (the particle dumps come at twice it).
pub const DUMP_EVERY_S: f64 = 0.05;

/// How long LIGGGHTS runs each stage, s of simulated time.
#[derive(Debug, Clone, Copy)]
struct Stages {
    /// From the insertion to the opening of the gate: siloscope ends its storage on a settled bed
    /// (r.m.s. speed under 1 % of √(g d) for 0.1 s); LIGGGHTS has no such stop, so a fixed time.
    settle_s: f64,
    /// From the opening of the gate to the end of the run.
    discharge_s: f64,
}

/// The export's record for the import: the scene's name, the model's numbers, the stage times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExportMeta {
    pub preset: String,
    pub siloscope_version: String,
    /// Time step, s.
    pub dt_s: f64,
    /// LIGGGHTS time at which the gate is removed, s.
    pub gate_open_s: f64,
    pub discharge_s: f64,
    /// Bodies inserted (the full circle).
    pub bodies: u64,
    /// Spheres per body (LIGGGHTS atoms per body).
    pub spheres_per_body: usize,
    /// One body's mass and volume as siloscope computes them, kg and m³.
    pub body_mass_kg: f64,
    pub body_volume_m3: f64,
    /// Volume-equivalent body diameter, m.
    pub body_diameter_m: f64,
    pub coarse_grain_factor: f64,
    pub moduli_divisor: f64,
    /// The outlet diameter the deck's walls leave open, m (absent in decks written before it was
    /// recorded: the scene's).
    #[serde(default)]
    pub outlet_diameter_m: Option<f64>,
    /// The difference from siloscope's own run of the same level, one line each.
    pub differences: Vec<String>,
}

/// A deck and its wall meshes, (file name, text) each, and the record for the import.
pub struct Export {
    pub files: Vec<(String, String)>,
    pub meta: ExportMeta,
}

/// `fix wall/gran` and `pair_style gran` options for the scene's rolling resistance.
fn contact_model(rolling: RollingModel) -> &'static str {
    match rolling {
        RollingModel::ConstantTorque => "model hertz tangential history rolling_friction cdt",
        RollingModel::Epsd => "model hertz tangential history rolling_friction epsd2",
    }
}

/// The STL files of the walls (the gate is a primitive plane, not a mesh) and the catch disc, and
/// the names of the meshes that carry wall stress (cylinder, hopper) and of those that do not.
fn wall_meshes(
    setup: &DemSetup,
    g: &siloscope_solvers::scene::Geometry,
    wall_top: f64,
) -> (Vec<(String, String)>, Vec<String>, Vec<String>) {
    let (b, catch_z) = (setup.params.template.bounding_radius, setup.params.catch_z);
    let band_h = g.top_z() / 40.0;
    let mut files = Vec::new();
    let mut stress_meshes = Vec::new();
    let mut plain_meshes = Vec::new();
    for (i, w) in setup.walls.iter().enumerate() {
        let (name, stressed) = match w.kind {
            WallKind::Gate => continue,
            WallKind::Cylinder => ("cylinder".to_string(), true),
            WallKind::Hopper => ("hopper".to_string(), true),
            WallKind::Floor => ("floor".to_string(), false),
            WallKind::Insert => (format!("insert{i}"), false),
        };
        let (mut a, mut top) = (w.a, w.b);
        if w.kind == WallKind::Cylinder {
            top[1] = wall_top;
            a[1] = a[1].min(top[1]);
        }
        let len = ((top[0] - a[0]).powi(2) + (top[1] - a[1]).powi(2)).sqrt();
        // wall rows no taller than a fortieth of the silo, so the import's bands resolve them
        let rows = if stressed { (len / band_h).ceil().max(1.0) as usize } else { 1 };
        files.push((format!("{name}.stl"), stl::revolve(&name, a, top, rows)));
        if stressed { stress_meshes.push(name) } else { plain_meshes.push(name) }
    }
    // the catch disc a little below the outlet, where siloscope counts a body as out
    let r_catch = 0.5 * setup.outlet_diameter_m + 4.0 * b;
    files.push(("catch.stl".into(), stl::revolve("catch", [0.0, catch_z], [r_catch, catch_z], 1)));

    (files, stress_meshes, plain_meshes)
}

/// One slab of a layered fill in the deck: its insertion region's heights, m, its bodies (the
/// full circle), the seed of its packing and how long it runs before the next, s.
struct Slab {
    z_lo: f64,
    z_hi: f64,
    bodies: u64,
    seed: u64,
    run_s: f64,
}

/// The deck's fill as siloscope's (`numerics.dem_fill_layers`, `dem::filling::slab_count`): the
/// insertion volume's height cut into slabs of equal count; slab k's region starts a bounding
/// radius over the bed the k slabs before it make at a solid fraction of 0.6 in the silo's section
/// (its bodies' centres a radius further up), never below the insertion volume's bottom, and
/// runs `level::SLAB_FALLS` free falls of a slab's height (LIGGGHTS has no stop on a calm bed).
/// One slab is the whole volume at once.
fn slabs(scene: &Scene, setup: &DemSetup, bodies: u64) -> Vec<Slab> {
    let ins = &setup.insertion;
    let (b, volume) = (setup.params.template.bounding_radius, setup.params.template.volume);
    let n = siloscope_solvers::dem::filling::slab_count(
        scene.numerics.dem_fill_layers,
        ins.z_hi - ins.z_lo,
        setup.particle_diameter_m,
    )
    .min(bodies.max(1) as usize);
    let h = (ins.z_hi - ins.z_lo) / n as f64;
    let seeds = primes_above(32452867, n);
    let g = &scene.geometry;
    (0..n)
        .map(|k| {
            let (before, here) = (bodies * k as u64 / n as u64, bodies * (k as u64 + 1) / n as u64);
            // over a hopper still filling, a slab (as wide as the cylinder) stays at the transition
            let z_lo = if k == 0 {
                ins.z_lo
            } else {
                (g.level_height_of_volume(before as f64 * volume / 0.6) + b).max(ins.z_lo)
            };
            // the slab's centres span h, as siloscope's cut of one packing; whole bodies (all_in)
            // need more room at either end (two bounding radii each: LIGGGHTS packs a thin region
            // of clumps looser than 0.28)
            Slab {
                z_lo,
                z_hi: z_lo + h + 4.0 * b,
                bodies: here - before,
                seed: seeds[k],
                run_s: level::SLAB_FALLS * (2.0 * h / GRAVITY).sqrt(),
            }
        })
        .collect()
}

/// Writes the region `name` (a cylinder of radius `r` between the heights `z`, m) and the
/// `fix name … insert/pack` that fills it with `bodies` bodies at rest, seeded by `seed`.
fn insertion(w: &mut String, name: &str, r: f64, (z_lo, z_hi): (f64, f64), seed: u64, bodies: u64) {
    let _ = writeln!(w, "region {name} cylinder z 0.0 0.0 {r:.6} {z_lo:.6} {z_hi:.6} units box");
    let _ = writeln!(
        w,
        "fix {name} all insert/pack seed {seed} distributiontemplate pdd vel constant 0.0 0.0 0.0 insert_every once overlapcheck yes all_in yes particles_in_region {bodies} region {name} ntry_mc 100000"
    );
}

/// The first `n` primes above `from` (LIGGGHTS' insertion seeds must be primes over 10 000).
fn primes_above(from: u64, n: usize) -> Vec<u64> {
    let is_prime = |x: u64| x > 1 && (2..).take_while(|d| d * d <= x).all(|d| !x.is_multiple_of(d));
    (from + 1..).filter(|&x| is_prime(x)).take(n).collect()
}

/// Each way the deck's run differs from siloscope's own run of the same level, one line each.
fn differences(scene: &Scene, setup: &DemSetup, stages: &Stages, bodies: u64, slabs: usize) -> Vec<String> {
    let (g, t, ins, catch_z) =
        (&scene.geometry, &setup.params.template, &setup.insertion, setup.params.catch_z);
    let rolling = scene.particles.as_ref().map(|p| p.rolling_model).unwrap_or_default();
    let mut differences = vec![
        format!(
            "the full circle with {bodies} bodies: LIGGGHTS has no rotational periodicity{}",
            if setup.sector_fraction < 1.0 {
                format!(
                    " (siloscope runs a {:.0}° wedge of {} bodies at this level)",
                    360.0 * setup.sector_fraction,
                    setup.count
                )
            } else {
                String::new()
            }
        ),
        format!(
            "walls are triangulated ({} facets per turn, chords within 0.1 % of the radius), not analytic surfaces of revolution",
            stl::FACETS_PER_TURN
        ),
        if slabs > 1 {
            format!(
                "the fill: fix insert/pack places each of the {slabs} slabs at rest at random in its slab of the insertion volume, over the bed the slabs before make at a solid fraction of 0.6, for {:.1} free falls of a slab's height each (siloscope: just over the bed's highest body, once the bed is calm)",
                level::SLAB_FALLS
            )
        } else {
            "the fill: fix insert/pack places the bodies at rest at random in the same insertion volume, all at once (another random packing, overlap-checked by LIGGGHTS)".into()
        },
        format!(
            "storage ends after a fixed {:.2} s from the last insertion (siloscope: when the r.m.s. speed stays under 1 % of sqrt(g d) for 0.1 s)",
            stages.settle_s
        ),
        format!(
            "bodies count as out when they cross a disc at z = {catch_z:.4} m (fix massflow/mesh); siloscope removes them below the same plane"
        ),
    ];
    if !t.is_sphere() {
        differences.push(format!(
            "clumps as fix multisphere of the same {} spheres (LIGGGHTS computes mass and inertia by Monte Carlo; siloscope's are {:.4e} kg, volume {:.4e} m³)",
            t.centres.len(),
            t.mass,
            t.volume
        ));
    }
    if rolling == RollingModel::Epsd {
        differences.push(
            "EPSD rolling resistance as LIGGGHTS epsd2 (spring capped at μr R* Fn, no viscous term)".into(),
        );
    }
    if g.insert.as_ref().is_some_and(|i| i.tip_z() > ins.z_lo) {
        differences.push(
            "the insert reaches into the insertion volume: insert/pack does not keep bodies out of it (siloscope places them clear of it)"
                .into(),
        );
    }

    differences
}

/// Writes the export of `scene` at the level of `opts` (the full circle: LIGGGHTS has no
/// rotational periodicity, so a wedge's bodies are multiplied out to the whole silo). Long because
/// it writes the deck's commands one by one in the deck's order, so that it reads as the deck does.
pub fn export(
    scene: &Scene,
    opts: &RunOptions,
    settle_s: Option<f64>,
    discharge_s: Option<f64>,
) -> Result<Export, String> {
    let setup = DemSetup::from_scene(scene, opts).map_err(|e| e.to_string())?;
    let pm = scene.particles.as_ref().ok_or("the scene has no [particles] section")?;
    let g = &scene.geometry;
    let t = &setup.params.template;
    let b = t.bounding_radius;
    let bodies = (setup.count as f64 / setup.sector_fraction).round() as u64;
    let divisor = setup.moduli_divisor;
    let (g_p, g_w) = (pm.shear_modulus_pa / divisor, pm.wall_shear_modulus_pa / divisor);
    let e_p = 2.0 * g_p * (1.0 + pm.poisson_ratio);
    let e_w = 2.0 * g_w * (1.0 + pm.wall_poisson_ratio);
    let dt = setup.params.dt;
    // unless given: the pour and settling as siloscope's budget estimates them, and the whole bed
    // at Beverloo's rate with half as much again
    let pour = level::expected_filling_time(scene, setup.particle_diameter_m).0;
    let grain = (setup.particle_diameter_m, setup.outlet_diameter_m);
    let empty = level::expected_simulated_time(scene, grain, 1.0, None) - pour;
    let stages = Stages {
        settle_s: settle_s.unwrap_or(pour.max(0.5)),
        discharge_s: discharge_s.unwrap_or(1.5 * empty),
    };
    let model = contact_model(pm.rolling_model);
    let pp = &pm.particle_particle;
    let pw = &pm.particle_wall;
    let ins = &setup.insertion;
    let wall_top = g.top_z().max(ins.z_hi + 2.0 * b);
    let catch_z = setup.params.catch_z;
    let (box_r, box_lo, box_hi) = (g.radius_m + 0.01, catch_z - 0.05, wall_top + 0.01);

    let (mut files, stress_meshes, plain_meshes) = wall_meshes(&setup, g, wall_top);
    let slabs = slabs(scene, &setup, bodies);
    let differences = differences(scene, &setup, &stages, bodies, slabs.len());

    let mut d = String::new();
    let w = &mut d;
    let _ = writeln!(
        w,
        "# LIGGGHTS-PUBLIC 3.8 deck of the siloscope scene `{}`, written by siloscope {}",
        scene.name,
        env!("CARGO_PKG_VERSION")
    );
    let _ =
        writeln!(w, "# Run it in this folder:  liggghts -in {DECK}   or   mpirun -np N liggghts -in {DECK}");
    let _ = writeln!(w, "# then:  siloscope import liggghts THIS_FOLDER --preset {} --out OUT", scene.name);
    let _ = writeln!(
        w,
        "# Model: {} bodies of {} sphere(s), d_eq {:.3} mm (coarse-grained x{:.2}), shear moduli / {divisor}, dt {dt:.4e} s = {:.1} % of the Rayleigh time",
        bodies,
        t.centres.len(),
        1e3 * setup.particle_diameter_m,
        setup.coarse_grain,
        100.0 * dt / setup.rayleigh_time_s
    );
    let fill_s = slabs.iter().filter(|_| slabs.len() > 1).fold(0.0, |t, s| t + s.run_s);
    let _ = writeln!(
        w,
        "# Stages: fill {fill_s:.3} s in {} slab(s), settle {:.3} s, gate removed at t = {:.3} s, discharge {:.3} s; wall stress and particles dumped every {:.3} s",
        slabs.len(),
        stages.settle_s,
        fill_s + stages.settle_s,
        stages.discharge_s,
        DUMP_EVERY_S
    );
    let _ = writeln!(w, "# Where this deck differs from siloscope's own run:");
    for diff in &differences {
        let _ = writeln!(w, "#  - {diff}");
    }
    // LIGGGHTS refuses a Young's modulus under 5 MPa or over 1 GPa in SI units unless told: the
    // divided particle moduli fall under the first, steel walls (208 GPa ÷ 100) over the second.
    let _ = writeln!(
        w,
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\nsoft_particles yes\nhard_particles yes\nprocessors * * *"
    );
    let _ = writeln!(
        w,
        "region domain block {:.6} {:.6} {:.6} {:.6} {:.6} {:.6} units box",
        -box_r, box_r, -box_r, box_r, box_lo, box_hi
    );
    let _ = writeln!(w, "create_box 2 domain");
    let _ = writeln!(w, "neighbor {:.6e} bin\nneigh_modify delay 0", setup.params.skin);
    let _ = writeln!(w, "# atom type 1: the bodies; type 2: the walls");
    let _ = writeln!(w, "fix m1 all property/global youngsModulus peratomtype {e_p:.6e} {e_w:.6e}");
    let _ = writeln!(
        w,
        "fix m2 all property/global poissonsRatio peratomtype {} {}",
        pm.poisson_ratio, pm.wall_poisson_ratio
    );
    let pair = |f: fn(&siloscope_solvers::scene::ContactPair) -> f64| {
        format!("{} {} {} {}", f(pp), f(pw), f(pw), f(pw))
    };
    let _ = writeln!(
        w,
        "fix m3 all property/global coefficientRestitution peratomtypepair 2 {}",
        pair(|c| c.restitution)
    );
    let _ = writeln!(
        w,
        "fix m4 all property/global coefficientFriction peratomtypepair 2 {}",
        pair(|c| c.sliding_friction)
    );
    let _ = writeln!(
        w,
        "fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {}",
        pair(|c| c.rolling_friction)
    );
    let _ = writeln!(w, "pair_style gran {model}\npair_coeff * *\ntimestep {dt:.6e}");
    let _ = writeln!(w, "fix gravi all gravity {GRAVITY} vector 0.0 0.0 -1.0");
    for m in stress_meshes.iter() {
        let _ = writeln!(w, "fix {m} all mesh/surface/stress file {m}.stl type 2");
    }
    for m in plain_meshes.iter() {
        let _ = writeln!(w, "fix {m} all mesh/surface file {m}.stl type 2");
    }
    let all: Vec<&String> = stress_meshes.iter().chain(plain_meshes.iter()).collect();
    let _ = writeln!(
        w,
        "fix walls all wall/gran {model} mesh n_meshes {} meshes {}",
        all.len(),
        all.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(" ")
    );
    let _ = writeln!(w, "# the outlet gate: the plane z = 0, removed to start the discharge");
    let _ = writeln!(w, "fix gate all wall/gran {model} primitive type 2 zplane 0.0");
    if t.is_sphere() {
        let _ = writeln!(
            w,
            "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant {} radius constant {:.6e}",
            pm.density_kg_m3, t.radii[0]
        );
    } else {
        let spheres: Vec<String> = t
            .centres
            .iter()
            .zip(&t.radii)
            .map(|(c, r)| format!("{:.6e} {:.6e} {:.6e} {:.6e}", c.x, c.y, c.z, r))
            .collect();
        let _ = writeln!(
            w,
            "fix pts all particletemplate/multisphere 15485863 atom_type 1 density constant {} nspheres {} ntry 1000000 spheres {} type 1",
            pm.density_kg_m3,
            t.centres.len(),
            spheres.join(" ")
        );
    }
    let _ = writeln!(w, "fix pdd all particledistribution/discrete 32452843 1 pts 1.0");
    // an insertion volume holds whole bodies (all_in), a hair inside the cylinder wall
    let r_ins = ins.r_max - 0.01 * b;
    if slabs.len() == 1 {
        insertion(w, "ins", r_ins, (ins.z_lo, ins.z_hi), 32452867, bodies);
    }
    if t.is_sphere() {
        let _ = writeln!(w, "fix integr all nve/sphere");
    } else {
        let _ = writeln!(w, "fix ms all multisphere");
    }
    let _ = writeln!(w, "fix catch all mesh/surface file catch.stl type 2");
    let _ = writeln!(w, "fix out_count all massflow/mesh mesh catch count once vec_side 0.0 0.0 -1.0");
    let _ = writeln!(w, "variable t equal time\nvariable mout equal f_out_count[1]");
    let every = |s: f64| ((s / dt).round() as u64).max(1);
    let _ = writeln!(
        w,
        "fix mass_out all print {} \"${{t}} ${{mout}}\" file mass.txt screen no title \"t_s mass_out_kg\"",
        every(0.01)
    );
    let _ = writeln!(
        w,
        "dump walls all mesh/vtk {} post/walls_*.vtk stress {}",
        every(DUMP_EVERY_S),
        stress_meshes.join(" ")
    );
    let _ = writeln!(
        w,
        "dump bodies all custom/vtk {} post/particles_*.vtk id type x y z vx vy vz radius",
        every(2.0 * DUMP_EVERY_S)
    );
    let _ = writeln!(
        w,
        "thermo_style custom step time atoms ke cpu\nthermo {}\nthermo_modify lost ignore norm no",
        every(0.1)
    );
    if slabs.len() > 1 {
        let _ = writeln!(
            w,
            "# the fill in {} slabs of the insertion volume, each released over the bed of the ones before (siloscope's dem_fill_layers)",
            slabs.len()
        );
    }
    for (k, s) in slabs.iter().enumerate().filter(|_| slabs.len() > 1) {
        insertion(w, &format!("ins{k}"), r_ins, (s.z_lo, s.z_hi), s.seed, s.bodies);
        let _ = writeln!(w, "run {}\nunfix ins{k}", every(s.run_s));
    }
    let _ = writeln!(w, "run {}", every(stages.settle_s));
    let _ = writeln!(
        w,
        "# the settled bed, for the bulk density\ndump settled all custom 1 settled.dump id type x y z radius\nrun 1\nundump settled"
    );
    let _ = writeln!(w, "unfix gate\nrun {}", every(stages.discharge_s));
    files.insert(0, (DECK.to_string(), d));
    let fill_steps: u64 = slabs.iter().filter(|_| slabs.len() > 1).map(|s| every(s.run_s)).sum();
    let gate_open_s = (fill_steps + every(stages.settle_s) + 1) as f64 * dt;
    let meta = ExportMeta {
        preset: scene.name.clone(),
        siloscope_version: env!("CARGO_PKG_VERSION").into(),
        dt_s: dt,
        gate_open_s,
        discharge_s: stages.discharge_s,
        bodies,
        spheres_per_body: t.centres.len(),
        body_mass_kg: t.mass,
        body_volume_m3: t.volume,
        body_diameter_m: setup.particle_diameter_m,
        coarse_grain_factor: setup.coarse_grain,
        moduli_divisor: divisor,
        outlet_diameter_m: Some(setup.outlet_diameter_m),
        differences,
    };
    Ok(Export { files, meta })
}

#[cfg(test)]
mod tests {
    use super::*;
    use siloscope_solvers::scene::{Resolution, resolve_preset};

    fn line<'a>(deck: &'a str, start: &str) -> &'a str {
        deck.lines().find(|l| l.starts_with(start)).unwrap_or_else(|| panic!("no `{start}` line"))
    }

    /// The deck runs the model siloscope's own coarse wheat run uses — the same time step, the
    /// moduli ÷ 100 (E = 2 G (1 + ν)), the same clump of three spheres, four times the wedge's
    /// bodies, poured in slabs that rise over one another (or at once, if the scene says so) —
    /// and says where it differs (the full circle instead of the wedge).
    #[test]
    fn the_deck_runs_the_model_of_siloscopes_own_run() {
        let scene = resolve_preset("wheat-200-60").unwrap();
        let opts =
            RunOptions { resolution: Some(Resolution::Coarse), until_fraction: 1.0, discharge_time_s: None };
        let setup = DemSetup::from_scene(&scene, &opts).unwrap();
        let e = export(&scene, &opts, None, None).unwrap();
        let deck = &e.files.iter().find(|f| f.0 == DECK).unwrap().1;
        let dt: f64 = line(deck, "timestep ").split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((dt / setup.params.dt - 1.0).abs() < 1e-6);
        let e_p: f64 = line(deck, "fix m1 ").split_whitespace().nth(6).unwrap().parse().unwrap();
        assert!((e_p / (2.0 * 3.58e8 / 100.0 * 1.4) - 1.0).abs() < 1e-6, "{e_p}");
        assert!(
            line(deck, "fix pts ").contains("multisphere") && line(deck, "fix pts ").contains("nspheres 3")
        );
        assert_eq!(e.meta.bodies, (setup.count as f64 * 4.0).round() as u64);
        // the fill in slabs: every body in one of them, each slab's region over the last
        let count = |l: &str| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let k = w.iter().position(|x| *x == "particles_in_region").unwrap();
            w[k + 1].parse::<u64>().unwrap()
        };
        let slabs: Vec<&str> = deck.lines().filter(|l| l.starts_with("fix ins")).collect();
        assert!(slabs.len() > 5, "{} slabs", slabs.len());
        assert_eq!(slabs.iter().map(|l| count(l)).sum::<u64>(), e.meta.bodies);
        let lows: Vec<f64> = deck
            .lines()
            .filter(|l| l.starts_with("region ins"))
            .map(|l| l.split_whitespace().nth(7).unwrap().parse().unwrap())
            .collect();
        assert!(lows.windows(2).all(|w| w[1] >= w[0]), "slabs rise: {lows:?}");
        assert!(e.meta.gate_open_s > lows.len() as f64 * 0.01, "the gate opens after the fill");
        // all at once when the scene asks for it
        let mut poured = scene.clone();
        poured.numerics.dem_fill_layers = 1;
        let p = export(&poured, &opts, None, None).unwrap();
        let deck1 = &p.files.iter().find(|f| f.0 == DECK).unwrap().1;
        assert!(line(deck1, "fix ins ").contains(&format!("particles_in_region {}", e.meta.bodies)));
        assert!(e.meta.differences.iter().any(|d| d.contains("90° wedge")));
        // every wall the deck names is a file of the export
        for m in line(deck, "fix walls ").split_whitespace().skip_while(|w| *w != "meshes").skip(1) {
            assert!(e.files.iter().any(|f| f.0 == format!("{m}.stl")), "{m}");
        }
    }
}
