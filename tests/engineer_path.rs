//! An engineer's path through the binary: `siloscope materials` lists EN 1991-4 Table E.1,
//! `siloscope new` writes a maize silo that `analytic` and `run` take, and `siloscope report`
//! writes one HTML file whose numbers are the run's `summary.json` and `analytic --json`'s, read
//! back from the file; a sweep folder gives its table; bad input is one line and exit status 2
//! with nothing written. With a headless browser on the machine (`chromium-headless-shell`, which
//! `.ci/run` installs and then requires through `SILOSCOPE_REQUIRE_BROWSER`), the report is
//! rendered and the picture checked not to be blank.

mod common;
use common::{fresh_dir, read_json, siloscope};

use std::path::Path;

/// The `data-value` numbers of the table with this id, in document order (NaN for `null`).
fn data_values(html: &str, table: &str) -> Vec<f64> {
    let start = html.find(&format!("<table id=\"{table}\"")).unwrap_or_else(|| panic!("no table {table}"));
    let body = &html[start..start + html[start..].find("</table>").unwrap()];
    body.split("data-value=\"")
        .skip(1)
        .map(|s| match &s[..s.find('"').unwrap()] {
            "null" => f64::NAN,
            v => v.parse().unwrap(),
        })
        .collect()
}

fn ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A 3 m maize silo, 6 m of wall over a 30° hopper, smooth steel: written, read, run, reported.
fn maize_silo(dir: &Path) -> String {
    let scene = dir.join("my-silo.toml");
    let s = scene.to_str().unwrap().to_string();
    ok(&siloscope(&[
        "new",
        "--diameter",
        "3",
        "--height",
        "6",
        "--hopper-angle",
        "30",
        "--outlet",
        "0.3",
        "--solid",
        "maize",
        "--wall-type",
        "d2",
        "--out",
        &s,
    ]));
    s
}

#[test]
fn materials_lists_every_solid_of_table_e1() {
    let out = siloscope(&["materials"]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    for key in ["default", "maize", "wheat", "sand", "cement-clinker", "soya-beans"] {
        assert!(text.lines().any(|l| l.starts_with(key)), "{key} missing:\n{text}");
    }
    assert_eq!(text.lines().count(), 25 + 3, "a title, a header, 25 solids and the units:\n{text}");
}

/// `new` → `analytic --json` → `run --rung fem` (filling) → `report`: every section is there, the
/// load-case table holds `analytic --json`'s values, the run's levels `summary.json`'s.
#[test]
fn a_new_silo_runs_and_its_report_carries_the_run_s_and_the_standard_s_numbers() {
    let dir = fresh_dir("engineer_path", "maize");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = maize_silo(&dir);
    let out = siloscope(&["analytic", "--preset", &scene, "--json"]);
    ok(&out);
    let analytic: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lc = &analytic["load_cases"];
    assert_eq!(lc["solid"], "Maize");
    assert_eq!(lc["action_assessment_class"], 1, "39.6 t of maize");
    let run = dir.join("run");
    ok(&siloscope(&[
        "run",
        "--preset",
        &scene,
        "--rung",
        "fem",
        "--until",
        "0",
        "--out",
        run.to_str().unwrap(),
    ]));
    let report = dir.join("report.html");
    let out = siloscope(&[
        "report",
        "--preset",
        &scene,
        "--run",
        run.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    ok(&out);
    let html = std::fs::read_to_string(&report).unwrap();
    for id in ["scene", "theory", "load-cases", "run"] {
        assert!(html.contains(&format!("<section id=\"{id}\"")), "no section {id}");
    }
    assert!(html.matches("<svg").count() >= 2, "the plots are inline SVG");
    for fetch in ["<script", "<link", "src=\"http", "href=\"http", "url(", "@import"] {
        assert!(!html.contains(fetch), "no script, nothing fetched: {fetch}");
    }
    // the load cases: per case K, μ, φ_i, then p_hf, p_wf, p_vf, p_he, p_we at the bottom (kPa);
    // the case's name carries no value
    let cases = data_values(&html, "wall-cases");
    for (i, name) in ["max_normal_pressure", "max_wall_friction", "max_vertical_load"].iter().enumerate() {
        let c = &lc["vertical_wall"][name];
        let b = &c["bottom_of_vertical_wall"];
        let row = &cases[8 * i..8 * i + 8];
        assert!((row[0] - c["K"].as_f64().unwrap()).abs() < 1e-12, "{name} K");
        assert!((row[1] - c["mu"].as_f64().unwrap()).abs() < 1e-12, "{name} μ");
        for (j, key) in ["p_hf_kpa", "p_wf_kpa", "p_vf_kpa", "p_he_kpa", "p_we_kpa"].iter().enumerate() {
            let want = b[key].as_f64().unwrap();
            assert!((row[3 + j] - want).abs() < 6e-5, "{name} {key}: {} against {want}", row[3 + j]);
        }
    }
    // the run's levels: z, its filling, the theory's filling, its discharge, the theory's
    let summary = read_json(&run.join("summary.json"));
    let levels = data_values(&html, "run-levels");
    for (i, l) in summary["levels"].as_array().unwrap().iter().enumerate() {
        assert!((levels[5 * i] - l["z_m"].as_f64().unwrap()).abs() < 1e-12);
        assert_eq!(levels[5 * i + 1], l["p_fill_kpa"].as_f64().unwrap(), "{}", l["name"]);
    }
    let figures = data_values(&html, "run-figures");
    assert_eq!(figures[figures.len() - 1], summary["steps"].as_f64().unwrap(), "the steps, last row");
    render_if_a_browser_is_here(&report, &dir.join("report.png"));
}

/// A sweep folder gives its table: one row per case, its varied value and rate as `sweep.csv`
/// has them.
#[test]
fn a_sweep_s_report_has_its_table() {
    let dir = fresh_dir("engineer_path", "sweep");
    let sweep = dir.join("sweep");
    ok(&siloscope(&[
        "sweep",
        "--preset",
        "corn-hopper-insert",
        "--rung",
        "analytic",
        "--vary",
        "insert.height_m=0.45:0.9:3",
        "--out",
        sweep.to_str().unwrap(),
    ]));
    let report = dir.join("report.html");
    ok(&siloscope(&["report", "--sweep", sweep.to_str().unwrap(), "--out", report.to_str().unwrap()]));
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(html.contains("<section id=\"sweep\"") && html.contains("<section id=\"load-cases\""));
    let values = data_values(&html, "sweep-rows");
    let csv = std::fs::read_to_string(sweep.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    // per row: the case number, the insert height, then the figures (rate first)
    let per_row = values.len() / rows.len();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(values[per_row * i], r[0].parse::<f64>().unwrap());
        assert_eq!(values[per_row * i + 1], r[2].parse::<f64>().unwrap(), "the insert height");
        assert_eq!(values[per_row * i + 2], r[7].parse::<f64>().unwrap(), "the rate");
    }
}

/// `siloscope new`'s arguments for a flat-floored silo, D 3 m, 6 m of wall, with this outlet and solid.
fn flat_silo<'a>(outlet: &'a str, solid: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "new",
        "--diameter",
        "3",
        "--height",
        "6",
        "--flat",
        "--outlet",
        outlet,
        "--solid",
        solid,
        "--out",
        out,
    ]
}

/// Bad input: no scene, a missing folder, an impossible silo — one line naming what to change,
/// exit status 2, and no file written.
#[test]
fn bad_input_is_one_line_exit_2_and_writes_nothing() {
    let dir = fresh_dir("engineer_path", "bad");
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("r.html");
    let o = out_file.to_str().unwrap();
    for (args, names) in [
        (vec!["report", "--out", o], "--preset"),
        (vec!["report", "--run", "/no/such/run", "--out", o], "--run"),
        (vec!["report", "--preset", "no-such-preset", "--out", o], "preset"),
        (flat_silo("4", "maize", o), "geometry.bottom.outlet_diameter_m"),
        (flat_silo("0.3", "marzipan", o), "bulk.solid"),
    ] {
        let out = siloscope(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(names), "{args:?} should name {names}: {err}");
        assert!(!out_file.exists(), "{args:?} wrote {o}");
    }
}

/// Renders the report with a headless browser, when there is one, and checks the picture is not
/// blank: at least 2 % of its pixels are not the page's white, in more than 16 colours.
fn render_if_a_browser_is_here(html: &Path, png: &Path) {
    let browser = ["chromium-headless-shell", "chromium", "firefox-esr"]
        .into_iter()
        .find(|b| std::process::Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()));
    let Some(browser) = browser else {
        assert!(
            std::env::var_os("SILOSCOPE_REQUIRE_BROWSER").is_none(),
            "SILOSCOPE_REQUIRE_BROWSER is set and no headless browser is installed"
        );
        eprintln!("no headless browser here: the report was read back, not rendered");
        return;
    };
    let args: Vec<String> = if browser == "firefox-esr" {
        vec!["--headless".into(), format!("--screenshot={}", png.display()), "--window-size=1100,2400".into()]
    } else {
        vec![
            "--no-sandbox".into(),
            "--disable-gpu".into(),
            format!("--screenshot={}", png.display()),
            "--window-size=1100,2400".into(),
        ]
    };
    let out = std::process::Command::new(browser)
        .args(&args)
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("run the browser");
    assert!(png.exists(), "{browser} wrote no screenshot: {}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(png).expect("a PNG").to_rgb8();
    let total = (img.width() * img.height()) as f64;
    let inked = img.pixels().filter(|p| p.0 != [255, 255, 255]).count() as f64;
    let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(
        inked / total > 0.02 && colours.len() > 16,
        "a blank page: {inked} of {total} pixels, {} colours",
        colours.len()
    );
}
