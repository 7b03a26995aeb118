//! `siloscope bench` through the binary, its simulated cases filtered out (`--only` a text no case
//! has): the analytic rows alone, in seconds. `bench.csv` is checked by content — one row a case at
//! the header's width, numbers where numbers belong, the worked examples within their references'
//! rounding (0.25 %: three significant figures) — and the plots are written.

mod common;

#[test]
fn bench_writes_its_rows_as_numbers_and_the_worked_examples_agree() {
    let dir = common::fresh_dir("bench_cli", "quick");
    let out =
        common::siloscope(&["bench", "--only", "no case is named this", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut reader = csv::Reader::from_path(dir.join("bench.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let col =
        |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no {name} column"));
    let (case, wall, error) = (col("case"), col("wall_time_s"), col("error"));
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert!(rows.len() >= 4, "{} rows", rows.len());
    let mut examples = 0;
    for r in &rows {
        assert_eq!(r.len(), header.len());
        let w: f64 = r[wall].parse().unwrap();
        assert!(w.is_finite() && w >= 0.0, "{}: wall {w}", &r[case]);
        assert!(r[case].starts_with("analytic"), "a simulated case ran: {}", &r[case]);
        if r[case].contains("worked example") {
            let e: f64 = r[error].parse().unwrap();
            assert!(e < 0.0025, "{}: {e}", &r[case]);
            examples += 1;
        }
    }
    assert_eq!(examples, 2);
    for plot in ["bench.svg", "bench.png"] {
        assert!(std::fs::metadata(dir.join(plot)).unwrap().len() > 1000, "{plot}");
    }
}

/// A `--reference` folder that cannot be read stops the bench before any case runs: exit status
/// 2 and one line naming the option and the file.
#[test]
fn a_bench_reference_that_cannot_be_read_is_refused_naming_the_option() {
    let dir = common::fresh_dir("bench_cli", "bad_reference");
    let missing = dir.join("no-such-run");
    let out = common::siloscope(&[
        "bench",
        "--reference",
        missing.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--reference") && err.contains("summary.json"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!dir.join("out").join("bench.csv").exists());
}
