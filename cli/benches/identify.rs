//! `wip identify` on a 60 s log at 500 Hz (30 000 rows): the Balboa of
//! `robots/balboa.toml` driven by `wip excite`'s references, logged with the
//! default sensors, identified from `robots/balboa-known.toml`. The
//! requirement is at most 2 s a log; the bench measures the whole fit
//! (reconstruction, regression, constraints, report) from rows in memory.

use criterion::{criterion_group, criterion_main, Criterion};
use wip_cli::identify::excite::{limits, references};
use wip_cli::identify::known::known_from_file;
use wip_cli::identify::reconstruct::Filtering;
use wip_cli::identify::{identify_rows, Settings};
use wip_sim::sensor_log::LogRow;
use wip_sim::sensors::EstimatorKind;

fn balboa_log() -> (wip_cli::identify::known::Known, Vec<LogRow>) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let known = known_from_file(std::path::Path::new(&format!(
        "{root}/robots/balboa-known.toml"
    )))
    .unwrap();
    let robot = wip_sim::robot::robot_from_file(std::path::Path::new(&format!(
        "{root}/robots/balboa.toml"
    )))
    .unwrap();
    let rows = references(&limits(&known, None), 60.0);
    let schedule: &'static wip_sim::references::References = Box::leak(Box::new(
        wip_sim::references::References::new("bench".into(), &rows).unwrap(),
    ));
    let text = "controller = \"lqr\"\nhorizon = 60.0\nsample_rate = 500.0\noutput_rate = 10.0\n[lqr]\nspeed = 0.0\nheading = 0.0\n";
    let mut scenario = wip_sim::scenario::file::from_toml(text, "bench").unwrap();
    scenario.set_robot(&robot, false).unwrap();
    let run = &mut scenario.runs[0];
    run.simulation.references = Some(schedule);
    run.simulation.estimator = EstimatorKind::Ekf;
    run.simulation.log_sensors = true;
    let mut log = Vec::new();
    wip_sim::run::run_observed_until(run, false, |s| log.extend(s.log), &|| false).unwrap();
    (known, log)
}

fn identify(c: &mut Criterion) {
    let (known, log) = balboa_log();
    let settings = Settings {
        known: "robots/balboa-known.toml".into(),
        logs: vec!["balboa.log.csv".into()],
        validate: None,
        filtering: Filtering {
            cutoff: 10.0,
            coulomb_rate: 0.1,
        },
    };
    let logs = vec![log];
    let mut group = c.benchmark_group("identify");
    group.sample_size(10);
    group.bench_function("balboa_60_s_at_500_hz", |b| {
        b.iter(|| identify_rows(&known, &settings, &logs, None).unwrap())
    });
    group.finish();
}

criterion_group!(benches, identify);
criterion_main!(benches);
