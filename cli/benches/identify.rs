//! `wip identify` on a 60 s log at 500 Hz (30 000 rows): the Balboa of
//! `robots/balboa.toml` driven by `wip excite`'s references, logged with the
//! default sensors, identified from `robots/balboa-known.toml`. The
//! requirement is at most 2 s a log; the bench measures the whole fit
//! (reconstruction, regression, constraints, report) from rows in memory.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

use wip_cli::identify::known::known_from_file;
use wip_cli::identify::reconstruct::Filtering;
use wip_cli::identify::study::excitation_log;
use wip_cli::identify::{identify_rows, Settings};
use wip_sim::sensor_log::LogRow;

fn balboa_log() -> (wip_cli::identify::known::Known, Vec<LogRow>) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let known = known_from_file(Path::new(&format!("{root}/robots/balboa-known.toml"))).unwrap();
    let robot =
        wip_sim::robot::robot_from_file(Path::new(&format!("{root}/robots/balboa.toml"))).unwrap();
    let log = excitation_log(&robot, (0.0, 0.0), &known, 60.0, false).unwrap();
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
