//! `wip export` end to end: the library it builds, linked into the example C
//! loop it writes by the machine's C compiler, balances the simulator's
//! plant and reproduces the Rust closed loop's torques (the same run of
//! `wip simulate`) within rounding, in f64 and in f32; its bad inputs are
//! refused with nothing written.

use std::io::{BufRead as _, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use wip_dynamics::State;
use wip_sim::precision::Precision;
use wip_sim::scenario::{resolve, Run};
use wip_sim::sensors::EstimatorKind;

fn wip(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wip"))
        .args(arguments)
        .output()
        .expect("wip runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wip-export-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Exports with `arguments` into a fresh directory, which it returns.
fn export(name: &str, arguments: &[&str]) -> PathBuf {
    let dir = scratch(name);
    let mut all = vec!["export", "--out", dir.to_str().unwrap()];
    all.extend_from_slice(arguments);
    let output = wip(&all);
    assert!(
        output.status.success(),
        "wip {all:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    dir
}

/// Compiles the exported `example.c` with the pipe board of `tests/c/` and
/// the library; returns the program.
fn compile_example(dir: &Path, with_std: bool) -> PathBuf {
    let program = dir.join("example-in-the-loop");
    let board = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("c");
    let status = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
        ])
        .arg("-I")
        .arg(dir)
        .arg("-I")
        .arg(&board)
        .arg("-DWIP_BOARD=\"pipe_board.h\"")
        .arg(dir.join("example.c"))
        .arg(dir.join("libwip_firmware.a"))
        .args(if with_std {
            &["-lpthread", "-ldl", "-lm"][..]
        } else {
            &["-lm"][..]
        })
        .arg("-o")
        .arg(&program)
        .status()
        .expect("the C compiler cc runs");
    assert!(status.success(), "cc could not build the example loop");
    program
}

/// The run `wip export` exported, built as the command builds it.
fn exported(scenario: &str, run_name: &str, estimator: EstimatorKind, precision: Precision) -> Run {
    let mut scenario = resolve(scenario).unwrap();
    scenario.set_sensing(None, estimator).unwrap();
    scenario.set_precision(precision);
    scenario
        .runs
        .into_iter()
        .find(|run| run.name == run_name)
        .unwrap()
}

/// The run's closed loop with the C program as its firmware: the torques
/// the wheels received at each sample.
fn with_c_firmware(run: &Run, program: &Path) -> (Vec<[f64; 2]>, State) {
    let mut child = Command::new(program)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the example loop runs");
    let mut to_c = child.stdin.take().unwrap();
    let mut from_c = BufReader::new(child.stdout.take().unwrap());
    let initial = run.initial;
    let mut first = true;
    let mut line = String::new();
    let (samples, last) = run
        .simulation
        .run_external(initial, &mut |reading, _period| {
            let imu = reading.imu;
            let (gyro, accelerometer) = imu.map_or(([0.0; 3], [0.0; 3]), |r| {
                (r.angular_velocity.into(), r.specific_force.into())
            });
            let counts = reading.encoder_counts;
            if first {
                first = false;
                let state: Vec<String> = initial.iter().map(|v| format!("{v:e}")).collect();
                writeln!(to_c, "{} {} {}", state.join(" "), counts[0], counts[1])
                    .map_err(|e| e.to_string())?;
            }
            writeln!(
                to_c,
                "{:e} {:e} {:e} {:e} {:e} {:e} {} {} {}",
                gyro[0],
                gyro[1],
                gyro[2],
                accelerometer[0],
                accelerometer[1],
                accelerometer[2],
                counts[0],
                counts[1],
                i32::from(imu.is_some())
            )
            .map_err(|e| e.to_string())?;
            to_c.flush().map_err(|e| e.to_string())?;
            line.clear();
            from_c.read_line(&mut line).map_err(|e| e.to_string())?;
            let values: Vec<f64> = line
                .split_whitespace()
                .map(|v| v.parse().map_err(|_| format!("not a torque: {line:?}")))
                .collect::<Result<_, _>>()?;
            match values[..] {
                [right, left] => Ok(wip_dynamics::Torques::new(right, left)),
                _ => Err(format!("not two torques: {line:?}")),
            }
        })
        .expect("the C firmware's closed loop runs");
    drop(to_c);
    let _ = child.wait();
    (samples.iter().map(|(_, _, t)| [t[0], t[1]]).collect(), last)
}

/// The same run's closed loop in Rust, as `wip simulate` runs it: its
/// torques and the state at the horizon.
fn in_rust(run: &Run) -> (Vec<[f64; 2]>, State) {
    let mut torques = Vec::new();
    let result = wip_sim::run::run_observed(run, false, |sample| {
        torques.push([sample.torques[0], sample.torques[1]]);
    })
    .expect("the run completes");
    assert!(result.metrics.fault.is_none());
    // The last observed sample is the horizon's, past the last command.
    torques.pop();
    let last = result.samples[result.samples.len() - 1].state;
    (torques, last)
}

/// The largest difference between the two loops' torques, and the largest
/// torque.
fn largest_difference(c: &[[f64; 2]], rust: &[[f64; 2]]) -> (f64, f64) {
    assert_eq!(c.len(), rust.len());
    let mut difference: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for (a, b) in c.iter().zip(rust) {
        for k in 0..2 {
            difference = difference.max((a[k] - b[k]).abs());
            largest = largest.max(b[k].abs());
        }
    }
    (difference, largest)
}

/// How the exported loop must agree with the Rust one.
#[derive(Clone, Copy, Debug)]
enum Agreement {
    /// Bit for bit: the library links std, whose float functions are the
    /// simulator's.
    Exact,
    /// Every torque within this fraction of the largest: libm's float
    /// functions differ from std's in the last bit of some results, and the
    /// closed loop carries the difference along.
    Within(f64),
    /// The run's outcome: the same final speed, heading and position within
    /// the claims' bands. In f32 the last-bit differences of libm grow
    /// through the encoders' quantization until the two loops' noise-driven
    /// wobbles are no longer sample for sample the same.
    Outcome,
}

fn reproduces(
    controller: &str,
    scenario: &str,
    run_name: &str,
    precision: Precision,
    agreement: Agreement,
) {
    let name = format!("{scenario}-{}-{agreement:?}", precision.name());
    let mut arguments = vec![
        "--controller",
        controller,
        "--scenario",
        scenario,
        "--estimator",
        "ekf",
        "--precision",
        precision.name(),
    ];
    let with_std = matches!(agreement, Agreement::Exact);
    if with_std {
        arguments.push("--with-std");
    }
    let dir = export(&name, &arguments);
    let program = compile_example(&dir, with_std);
    let run = exported(scenario, run_name, EstimatorKind::Ekf, precision);
    let (c, c_last) = with_c_firmware(&run, &program);
    let (rust, rust_last) = in_rust(&run);
    let (difference, largest) = largest_difference(&c, &rust);
    let identical = c.iter().zip(&rust).take_while(|(a, b)| a == b).count();
    eprintln!(
        "{scenario} ({controller}, {}, {}): {} samples, bit for bit for the first {:.3} s, largest torque difference {difference:e} N m of {largest} N m; final states {c_last:?} and {rust_last:?}",
        precision.name(),
        if with_std { "std" } else { "no_std" },
        c.len(),
        identical as f64 * run.simulation.sample_period
    );
    match agreement {
        Agreement::Exact => assert!(
            difference == 0.0,
            "{name}: the C loop's torques differ from the Rust loop's by {difference} N m"
        ),
        Agreement::Within(tolerance) => assert!(
            difference <= tolerance * largest,
            "{name}: the C loop's torques differ from the Rust loop's by {difference} N m (largest torque {largest} N m, tolerance {tolerance} of it)"
        ),
        Agreement::Outcome => {
            use wip_dynamics::state;
            let speed = (c_last[state::SPEED] - rust_last[state::SPEED]).abs();
            let heading = (c_last[state::YAW] - rust_last[state::YAW]).abs();
            let position = (c_last[state::X_O] - rust_last[state::X_O])
                .hypot(c_last[state::Y_O] - rust_last[state::Y_O]);
            assert!(
                speed <= wip_sim::claim::SPEED_BAND
                    && heading <= wip_sim::claim::HEADING_BAND
                    && position <= 0.05,
                "{name}: the C loop ends {speed} m/s, {heading} rad and {position} m from the Rust loop"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_c_loop_linking_std_reproduces_fig3_bit_for_bit_in_f64_and_f32() {
    reproduces(
        "velocity",
        "fig3",
        "fig3-cz-R",
        Precision::F64,
        Agreement::Exact,
    );
    reproduces(
        "velocity",
        "fig3",
        "fig3-cz-R",
        Precision::F32,
        Agreement::Exact,
    );
}

#[test]
fn the_c_loop_linking_std_reproduces_fig7_bit_for_bit_in_f64_and_f32() {
    reproduces("position", "fig7", "fig7", Precision::F64, Agreement::Exact);
    reproduces("position", "fig7", "fig7", Precision::F32, Agreement::Exact);
}

#[test]
fn the_no_std_c_loop_reproduces_fig3_and_fig7_within_rounding_in_f64() {
    reproduces(
        "velocity",
        "fig3",
        "fig3-cz-R",
        Precision::F64,
        Agreement::Within(1e-7),
    );
    reproduces(
        "position",
        "fig7",
        "fig7",
        Precision::F64,
        Agreement::Within(1e-7),
    );
}

#[test]
fn the_no_std_c_loop_reproduces_the_outcome_of_fig3_and_fig7_in_f32() {
    reproduces(
        "velocity",
        "fig3",
        "fig3-cz-R",
        Precision::F32,
        Agreement::Outcome,
    );
    reproduces(
        "position",
        "fig7",
        "fig7",
        Precision::F32,
        Agreement::Outcome,
    );
}

/// Runs `tests/c/duties.c` against the library in `dir` for the run's
/// initial state and first reading: wip_duties's status, the first update's
/// torques and their duties.
fn first_duties(dir: &Path, run: &Run, supply: f64) -> (i32, [f64; 2], [f64; 2]) {
    let program = dir.join("duties");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/duties.c");
    let status = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-I"])
        .arg(dir)
        .arg(source)
        .arg(dir.join("libwip_firmware.a"))
        .args(["-lm", "-o"])
        .arg(&program)
        .status()
        .expect("cc runs");
    assert!(status.success());
    let mut child = Command::new(&program)
        .arg(format!("{supply:e}"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let state: Vec<String> = run.initial.iter().map(|v| format!("{v:e}")).collect();
    let mut input = child.stdin.take().unwrap();
    // Upright and still, at the encoders' start.
    writeln!(input, "{} 0 0", state.join(" ")).unwrap();
    writeln!(input, "0 0 0 0 0 9.81 0 0 1").unwrap();
    drop(input);
    let output = child.wait_with_output().unwrap();
    assert!(
        output.status.success(),
        "duties.c failed: {:?}",
        output.status
    );
    let text = String::from_utf8(output.stdout).unwrap();
    let values: Vec<f64> = text
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    (
        values[0] as i32,
        [values[1], values[2]],
        [values[3], values[4]],
    )
}

#[test]
fn the_duties_of_a_voltage_drive_are_the_motor_maps_at_the_estimate() {
    use wip_control::motor_map::MotorMap;
    use wip_dynamics::{AnyModel, Dynamics, Torques};
    let balboa = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/balboa.toml");
    let dir = export(
        "duties-balboa",
        &[
            "--controller",
            "velocity",
            "--robot",
            balboa.to_str().unwrap(),
            "--estimator",
            "complementary",
        ],
    );
    let mut scenario = resolve("fig3").unwrap();
    let robot = wip_sim::robot::robot_from_file(&balboa).unwrap();
    scenario.set_robot(&robot, false).unwrap();
    let run = scenario.runs.remove(0);
    // Half the nominal supply: the duties are against the nominal one,
    // which the firmware uses unless the supply is compensated.
    let (status, torques, duties) = first_duties(&dir, &run, 3.6);
    assert_eq!(status, 0, "wip_duties's status");
    let wip_sim::plant::Drive::Voltage(motor) = run.simulation.drive else {
        panic!("the Balboa is driven in volts");
    };
    let model = AnyModel::new(&run.simulation.design_params()).unwrap();
    let voltages =
        model.voltages_from_torques(&motor, &run.initial, &Torques::new(torques[0], torques[1]));
    let expected = MotorMap {
        nominal_supply: motor.supply_voltage,
        compensate_supply: false,
        dead_zone: None,
    }
    .duties(&voltages, 3.6)
    .unwrap();
    assert!(duties.iter().any(|d| d.abs() > 1e-3), "duties {duties:?}");
    for k in 0..2 {
        assert!(
            (duties[k] - expected[k]).abs() <= 1e-12,
            "wheel {k}: duty {} where the motor map gives {}",
            duties[k],
            expected[k]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_torque_drive_has_no_duties() {
    let dir = export("duties-table-i", &["--controller", "velocity"]);
    let run = exported("fig3", "fig3-cz-R", EstimatorKind::Ekf, Precision::F64);
    let (status, _, duties) = first_duties(&dir, &run, 12.0);
    assert_eq!(status, 4, "WIP_NOT_APPLICABLE");
    assert_eq!(duties, [0.0, 0.0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_export_exits_2_naming_the_value_and_writes_nothing() {
    let balboa_gains = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/balboa-lqr.toml");
    let cases: [(&[&str], &str); 7] = [
        (
            &["--controller", "lqr", "--scenario", "fig7"],
            "the scenario `fig7` has no run of that controller",
        ),
        (
            &[
                "--controller",
                "lqr",
                "--gains",
                balboa_gains.to_str().unwrap(),
            ],
            "the gains were tuned for robot `Pololu Balboa",
        ),
        (&["--controller", "velocity", "--precision", "f16"], "f16"),
        (
            &["--controller", "velocity", "--estimator", "truth"],
            "[possible values: complementary, ekf]",
        ),
        (
            &["--controller", "velocity", "--tilt-limit", "2"],
            "accepted values are a number in (0, π/2] rad",
        ),
        (&["--controller", "kalman"], "'kalman'"),
        (
            &["--controller", "velocity", "--target", "no-such-triple"],
            "building the firmware library failed",
        ),
    ];
    for (index, (arguments, expected)) in cases.iter().enumerate() {
        let dir = scratch(&format!("bad-{index}"));
        let mut all = vec!["export", "--out", dir.to_str().unwrap()];
        all.extend_from_slice(arguments);
        let output = wip(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{arguments:?}: {stderr}");
        assert!(stderr.contains(expected), "{arguments:?}: {stderr}");
        assert!(!dir.exists(), "{arguments:?} wrote {}", dir.display());
    }
}
