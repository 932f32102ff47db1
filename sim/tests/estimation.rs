//! The estimators in the closed loop on the simulated sensors: the EKF's
//! budget on Fig. 4's start, the complementary filter beside it, seeded
//! determinism, and the sensors' settings checked before a run.

use wip_sim::run::{run, RunResult};
use wip_sim::scenario::{fig4, Run};
use wip_sim::sensors::{EstimatorKind, SensorConfig};
use wip_sim::simulate::SimulationError;

fn with_sensing(mut run: Run, estimator: EstimatorKind, sensors: SensorConfig) -> Run {
    run.simulation.estimator = estimator;
    run.simulation.sensors = sensors;
    run
}

fn estimation(result: &RunResult) -> wip_sim::metrics::EstimationMetrics {
    result
        .metrics
        .estimation
        .expect("a run with an estimator has estimation metrics")
}

#[test]
fn ekf_on_fig4_start_meets_its_pitch_and_bias_budget_with_the_complementary_filter_beside_it() {
    // The default sensors: an MPU-6050 0.3 m above the axle with 0.5 °/s of
    // gyro bias at start, 1024-count encoders; the ideal plant.
    let sensors = SensorConfig::default();
    assert_eq!((sensors.mount.x, sensors.mount.z), (0.0, 0.3));
    for setup in fig4().runs {
        let ekf = run(&with_sensing(setup.clone(), EstimatorKind::Ekf, sensors)).unwrap();
        let filter = run(&with_sensing(
            setup.clone(),
            EstimatorKind::Complementary,
            sensors,
        ))
        .unwrap();
        let (e, c) = (estimation(&ekf), estimation(&filter));
        println!(
            "{}: EKF pitch error RMS {:.4}°, max {:.4}°, bias error after 10 s ≤ {:.4} °/s; complementary RMS {:.4}°, max {:.4}°, bias error after 10 s ≤ {:.4} °/s",
            setup.name,
            e.pitch_error_rms_deg,
            e.pitch_error_max_deg,
            e.gyro_bias_error_max_after_10_s_deg_s,
            c.pitch_error_rms_deg,
            c.pitch_error_max_deg,
            c.gyro_bias_error_max_after_10_s_deg_s
        );
        assert!(ekf.metrics.fault.is_none(), "{:?}", ekf.metrics.fault);
        assert!(e.pitch_error_rms_deg <= 0.1, "{e:?}");
        assert!(e.pitch_error_max_deg <= 0.5, "{e:?}");
        assert!(e.gyro_bias_error_max_after_10_s_deg_s <= 0.05, "{e:?}");
        // The complementary filter reads the robot's acceleration as tilt
        // (false tilt): its worst error is larger.
        assert!(c.pitch_error_max_deg > e.pitch_error_max_deg, "{c:?}");
    }
}

#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let setup = fig4().runs.remove(0);
    let mut sensors = SensorConfig::default();
    let first = run(&with_sensing(setup.clone(), EstimatorKind::Ekf, sensors)).unwrap();
    let again = run(&with_sensing(setup.clone(), EstimatorKind::Ekf, sensors)).unwrap();
    assert_eq!(first.samples, again.samples);
    sensors.seed += 1;
    let other = run(&with_sensing(setup, EstimatorKind::Ekf, sensors)).unwrap();
    assert_ne!(first.samples, other.samples);
}

#[test]
fn an_imu_slower_than_the_loop_is_read_at_its_rate_and_a_faster_one_refused() {
    let setup = fig4().runs.remove(0);
    let mut sensors = SensorConfig {
        imu_rate: Some(250.0),
        ..SensorConfig::default()
    };
    let slow = run(&with_sensing(setup.clone(), EstimatorKind::Ekf, sensors)).unwrap();
    let e = estimation(&slow);
    println!("EKF with a 250 Hz IMU under a 1 kHz loop: {e:?}");
    assert!(
        slow.metrics.fault.is_none() && e.pitch_error_max_deg < 1.0,
        "{e:?}"
    );
    sensors.imu_rate = Some(2000.0);
    match run(&with_sensing(setup, EstimatorKind::Ekf, sensors)) {
        Err(SimulationError::InvalidSetting { table, setting }) => {
            assert_eq!(
                (table, setting.name, setting.value),
                ("sensors", "imu.rate", 2000.0)
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn hub_motor_hall_encoders_of_90_counts_still_balance_fig4_with_the_ekf() {
    let setup = fig4().runs.remove(0);
    let sensors = SensorConfig {
        counts_per_revolution: 90,
        ..SensorConfig::default()
    };
    let result = run(&with_sensing(setup, EstimatorKind::Ekf, sensors)).unwrap();
    let e = estimation(&result);
    let v = result.metrics.final_state["v"];
    println!("EKF with 90-count encoders: {e:?}, final v = {v} m/s");
    assert!(result.metrics.fault.is_none());
    assert!((v - 7.0).abs() < 0.1, "{v}");
}

#[test]
fn the_documented_sensors_file_holds_the_defaults() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cli/scenarios/sensors.toml");
    let parsed = wip_sim::scenario::sensors_from_file(std::path::Path::new(path)).unwrap();
    let defaults = SensorConfig::default();
    // Degrees and µg convert to SI with one rounding each.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1e-300);
    assert_eq!(parsed.mount, defaults.mount);
    assert_eq!(parsed.imu_rate, defaults.imu_rate);
    assert!(close(
        parsed.gyro_noise_density,
        defaults.gyro_noise_density
    ));
    assert!(close(
        parsed.gyro_bias_random_walk,
        defaults.gyro_bias_random_walk
    ));
    assert!(close(parsed.gyro_full_scale, defaults.gyro_full_scale));
    assert!(close(
        parsed.accelerometer_noise_density,
        defaults.accelerometer_noise_density
    ));
    assert!(close(
        parsed.accelerometer_full_scale,
        defaults.accelerometer_full_scale
    ));
    for axis in 0..3 {
        assert!(close(parsed.gyro_bias[axis], defaults.gyro_bias[axis]));
        assert_eq!(
            parsed.accelerometer_bias[axis],
            defaults.accelerometer_bias[axis]
        );
    }
    assert_eq!(parsed.counts_per_revolution, defaults.counts_per_revolution);
    assert_eq!(parsed.seed, defaults.seed);
}

#[test]
fn the_ekf_on_composed_kernels_estimates_fig4_as_its_update_with_separate_kernels_did() {
    use wip_control::ekf::Ekf;
    use wip_control::estimator::Estimator;
    use wip_dynamics::AnyModel;
    use wip_peers::ekf::SeparateKernelsEkf;
    use wip_sim::sensors::{ekf_settings, SensorSuite};
    // Both filters read the same simulated sensors along the closed loop of
    // each Fig. 4 run (the EKF in the loop), sample by sample.
    let sensors = SensorConfig::default();
    let mut largest: f64 = 0.0;
    for setup in fig4().runs {
        let setup = with_sensing(setup, EstimatorKind::Ekf, sensors);
        let mut samples = Vec::new();
        wip_sim::run::run_observed(&setup, false, |sample| {
            samples.push((sample.time, sample.state, sample.torques))
        })
        .unwrap();
        let simulation = &setup.simulation;
        let model = AnyModel::new(&simulation.params).unwrap();
        let rate = 1.0 / simulation.sample_period;
        let start = samples[0].1;
        let mut suite = SensorSuite::new(&sensors, &model, rate, &start);
        let counts = suite.counts(&start);
        let settings = ekf_settings(&sensors, rate);
        let mut composed = Ekf::with_model(model, settings, &start, counts).unwrap();
        let mut separate = SeparateKernelsEkf::with_model(model, settings, &start, counts);
        for (time, state, torques) in &samples {
            let reading = suite.read(*time, state, torques);
            let a = composed
                .update(&reading, torques, simulation.sample_period)
                .unwrap();
            let b = separate
                .update(&reading, torques, simulation.sample_period)
                .unwrap();
            for i in 3..7 {
                let difference = (a.state[i] - b.state[i]).abs();
                let scale = b.state[i].abs().max(1e-3);
                largest = largest.max(difference / scale);
            }
            for k in 0..3 {
                largest = largest.max((a.gyro_bias[k] - b.gyro_bias[k]).abs() / 1e-3);
            }
        }
        println!(
            "{}: {} samples, largest difference of the estimates so far {largest:.3e} (relative, floor 1e-3)",
            setup.name,
            samples.len()
        );
    }
    // Rounding only: the two updates differ in the order of their
    // arithmetic, not in what they compute.
    assert!(largest <= 1e-9, "{largest:e}");
}
