//! Scenarios as a user writes them: the mode is stated and an input it would ignore is an error
//! at its line; unknown names get a "did you mean"; absurd stop times are refused; the summary of
//! a run shorter than the wave ramp is the mean of what was run, never "-0.0".
use hydrowave::scenario::Scenario;
use hydrowave::summary::{fixed, lines, summarize};
use std::path::PathBuf;

fn scenario(name: &str, text: &str) -> (PathBuf, Result<Scenario, String>) {
    let dir = std::env::temp_dir().join(format!("hydrowave-scenarios-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let s = Scenario::from_file(&path).map_err(|e| e.to_string());
    (path, s)
}

fn run_error(name: &str, text: &str) -> String {
    let (_, s) = scenario(name, text);
    match s.and_then(|s| s.run(|_| {}).map(|_| ()).map_err(|e| e.to_string())) {
        Ok(()) => panic!("{name}: expected an error"),
        Err(e) => e,
    }
}

#[test]
fn inputs_the_mode_ignores_are_errors_at_their_line() {
    let e = run_error(
        "closed_with_command",
        "mode = \"closed_loop\"\nstop_time = 0.1\n\n[inputs]\nvalve_command = { kind = \"step\", time = 0.01, before = 0, after = 5 }\n",
    );
    assert!(
        e.contains("line 5") && e.contains("valve_command") && e.contains("controller.mode = 0"),
        "{e}"
    );
    let e = run_error(
        "open_with_reference",
        "mode = \"open_loop\"\nstop_time = 0.1\n[inputs]\nposition_reference = { kind = \"constant\", value = 0.01 }\n",
    );
    assert!(
        e.contains("line 4") && e.contains("position_reference") && e.contains("open loop"),
        "{e}"
    );
    let e = run_error(
        "generated_and_input",
        "mode = \"closed_loop\"\nstop_time = 0.1\n[parameters]\n\"reference.kind\" = 2\n[inputs]\nposition_reference = { kind = \"constant\", value = 0.01 }\n",
    );
    assert!(e.contains("reference.kind"), "{e}");
    let e = run_error("no_mode", "stop_time = 0.1\n");
    assert!(e.contains("mode = \"open_loop\""), "{e}");
    let e = run_error(
        "contradiction",
        "mode = \"open_loop\"\nstop_time = 0.1\n[parameters]\n\"controller.mode\" = 1\n",
    );
    assert!(e.contains("line 4") && e.contains("contradicts"), "{e}");
    let e = run_error(
        "rod_a_as_thick_as_the_bore",
        "mode = \"open_loop\"\nstop_time = 0.1\n[parameters]\n\"cylinder.rod_a\" = 0.05\n",
    );
    assert!(
        e.contains("cylinder.rod_a = 0.05 m must be smaller than cylinder.bore")
            && e.contains("chamber A"),
        "{e}"
    );
    let e = run_error(
        "upside_down",
        "mode = \"open_loop\"\nstop_time = 0.1\n[parameters]\n\"load.inclination\" = 3.14\n",
    );
    assert!(
        e.contains("line 4")
            && e.contains("load.inclination")
            && e.contains("outside its physical range"),
        "{e}"
    );
}

#[test]
fn unknown_names_get_a_suggestion_and_absurd_stop_times_a_refusal() {
    let e = run_error(
        "typo",
        "mode = \"open_loop\"\nstop_time = 0.1\n\n[parameters]\n\"valve.omega\" = 535\n",
    );
    assert!(
        e.contains("typo.toml: line 5") && e.contains("did you mean 'valve.omega_n'"),
        "{e}"
    );
    let e = run_error("long", "mode = \"open_loop\"\nstop_time = 1e7\n");
    assert!(e.contains("line 2") && e.contains("at most 86400"), "{e}");
}

#[test]
fn a_run_shorter_than_the_ramp_is_summarised_over_what_was_run() {
    let (_, s) = scenario(
        "short_sea",
        "mode = \"closed_loop\"\nstop_time = 2.0\noutput_interval = 0.001\n[parameters]\n\"reference.kind\" = 2\n",
    );
    let s = s.unwrap();
    let run = s.run(|_| {}).unwrap();
    let p = s.parameters().unwrap();
    let sum = summarize(&run, &p);
    let mean = |c: &str| {
        let v = run.series(c);
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert_eq!(
        sum.from_s, 0.0,
        "2 s is inside the 10 s ramp: the figures cover the whole run"
    );
    assert!(
        (sum.pto_mean_power_w - mean("pto_power")).abs() < 1e-9 * mean("pto_power").abs().max(1.0)
    );
    assert!(
        (sum.hydraulic_mean_power_w - mean("hydraulic_power")).abs()
            < 1e-9 * mean("hydraulic_power").abs().max(1.0)
    );
    let text = lines(&sum, &run, &p).join("\n");
    assert!(text.contains("tracking error over the whole run"), "{text}");
    assert!(!text.contains("-0.0"), "{text}");
    assert_eq!(fixed(-0.00001, 1), "0.0");
    assert_eq!(fixed(-0.5, 1), "-0.5");
}

#[test]
fn a_synthesised_sea_is_an_input_csv_as_written_and_is_not_a_staircase() {
    let dir = std::env::temp_dir().join(format!("hydrowave-sea-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sea = hydrowave::sea::Sea {
        hs: 0.6,
        tp: 8.0,
        gamma: 3.3,
        components: 200,
        seed: 3,
        duration_s: 200.0,
        dt_s: 0.25,
        scale: Some(5.0),
    };
    sea.write(&dir.join("sea.csv")).unwrap();
    std::fs::write(
        dir.join("sea.toml"),
        "mode = \"closed_loop\"\nstop_time = 60\noutput_interval = 0.01\ninput_csv = \"sea.csv\"\n[parameters]\n\"reference.kind\" = 0\n",
    )
    .unwrap();
    let s = Scenario::from_file(&dir.join("sea.toml")).unwrap();
    let run = s.run(|_| {}).unwrap();
    // Hs 0.6 m, Tp 8 s at 1:5: the sea's own speeds stay near 2 pi Hs/2 / Tp at model scale
    // (0.1 m/s, peaks a few times that); a held 0.11 s staircase would ask for metres per second.
    assert!(
        run.demand.max_speed_m_s < 0.5,
        "{} m/s",
        run.demand.max_speed_m_s
    );
    assert!(run.demand.max_excursion_m > 0.02);
}

#[test]
fn a_run_written_as_csv_reads_back_to_the_same_numbers() {
    let (path, s) = scenario(
        "csv_round_trip",
        "mode = \"closed_loop\"\nstop_time = 20.0\n[parameters]\n\"reference.kind\" = 3\n",
    );
    let run = s.unwrap().run(|_| {}).unwrap();
    let csv = path.with_extension("csv");
    run.write_csv(&csv).unwrap();
    let mut rdr = csv::Reader::from_path(&csv).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, run.columns);
    let mut rows = 0;
    for (k, record) in rdr.records().enumerate() {
        let record = record.unwrap();
        for (c, text) in record.iter().enumerate() {
            let v: f64 = text.parse().unwrap();
            assert_eq!(
                v.to_bits(),
                run.values[c][k].to_bits(),
                "row {k} {}",
                run.columns[c]
            );
        }
        rows += 1;
    }
    // 20 s at 1 ms: more rows than one formatting block, so the blocks join in order.
    assert_eq!(rows, run.len());
    assert!(rows > 8192 * 2);
}

#[test]
fn a_run_written_as_parquet_reads_back_to_the_same_numbers_in_the_same_columns() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let (path, s) = scenario(
        "parquet_round_trip",
        "mode = \"closed_loop\"\nstop_time = 3.0\n[parameters]\n\"reference.kind\" = 3\n",
    );
    let run = s.unwrap().run(|_| {}).unwrap();
    let table = path.with_extension("parquet");
    run.write_parquet(&table).unwrap();
    let reader = SerializedFileReader::new(std::fs::File::open(&table).unwrap()).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    assert_eq!(names, run.columns);
    assert_eq!(
        reader.metadata().file_metadata().num_rows() as usize,
        run.len()
    );
    let mut rows = 0;
    for row in reader.get_row_iter(None).unwrap() {
        let row = row.unwrap();
        for (c, (_, field)) in row.get_column_iter().enumerate() {
            let parquet::record::Field::Double(v) = field else {
                panic!("column {} is not a double: {field:?}", run.columns[c]);
            };
            assert_eq!(v.to_bits(), run.values[c][rows].to_bits());
        }
        rows += 1;
    }
    assert_eq!(rows, run.len());
}
