//! A diagnosis does not depend on how many threads run it: report.json is the same, byte for
//! byte, on one thread and on two (the fits and the screens' groups run in parallel; every
//! result is ordered by what it is, never by when it finished, and a group is fixed by its
//! probes, not by the threads), nor on whether it runs inside a pool's worker or on a thread
//! of its own, as the command line's does (there a lone fit splits its Jacobian's columns
//! between two groups, each led by its own replay of the base).
use hydrowave::diagnose::{diagnose, output::report::report_json};
use hydrowave::emulator::{suites, synthesize};
use hydrowave::recording::Recording;

fn report_on(threads: usize, rec: &Recording) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| report_here(rec))
}

/// The report of a diagnosis run on the calling thread.
fn report_here(rec: &Recording) -> String {
    let d = diagnose(std::slice::from_ref(rec), &|_: &str| {}).unwrap();
    serde_json::to_string_pretty(&report_json(&d, rec)).unwrap()
}

#[test]
fn one_thread_and_two_write_the_same_report() {
    let dir = std::env::temp_dir().join(format!("hydrowave-threads-{}", std::process::id()));
    // A wrong stated value beside an effect (suspects, a corrected fit), two effects at once
    // (the structure search) and physics outside the vocabulary (the discovery's screens, whose
    // probes are replayed in groups along the base's replay); and a log long enough to be
    // fitted coarse to fine, its carried model finished on every row (20 s trains on 13 s).
    for (name, duration_s) in [
        ("dead_time_and_wrong_pto_damping", 8.0),
        ("pair_dead_time_leakage", 8.0),
        ("outside_coil_warming", 8.0),
        ("pair_dead_time_leakage", 20.0),
    ] {
        let spec = suites::trust_suite(duration_s)
            .into_iter()
            .chain(suites::outside_suite(duration_s))
            .find(|s| s.name == name)
            .unwrap();
        let rec = Recording::read(&synthesize(&spec, &dir).unwrap()).unwrap();
        let (one, two) = (report_on(1, &rec), report_on(2, &rec));
        assert!(
            one == two,
            "{name} ({duration_s} s): the reports differ between 1 and 2 threads"
        );
        // The test's own thread is no pool worker: the global pool runs the stages.
        assert!(rayon::current_thread_index().is_none());
        assert!(
            one == report_here(&rec),
            "{name} ({duration_s} s): the report differs off the pool"
        );
    }
}
