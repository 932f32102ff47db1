//! The imperfections of a builder's robot, each against a check of its own:
//! the driver's dead zone and the firmware's inverse of it, the battery's
//! charge against the integral of the current the windings carry, the
//! loop's jitter and overruns, a rotated IMU, and a balance point the
//! controller does not know.

use std::path::Path;

use wip_dynamics::{state, Dynamics, State, Torques};
use wip_sim::integrate::rk4;
use wip_sim::plant::{
    Battery, Compensation, DeadZoneSetting, Drive, LoopTiming, Plant, PowerState,
};
use wip_sim::robot::{robot_from_file, Robot};
use wip_sim::run::run;
use wip_sim::scenario::{from_toml, Run};
use wip_sim::sensors::SensorSuite;

fn balboa() -> Robot {
    robot_from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/balboa.toml")).unwrap()
}

/// The LQR baseline's run on Balboa (a voltage drive) over `horizon` s at
/// 500 Hz, every sample kept, from a small tilt to 0.3 m/s; its torque weight
/// by Bryson's rule on half of m_b g c_z.
fn balboa_lqr(horizon: f64) -> Run {
    let robot = balboa();
    let p = &robot.params;
    let largest = 0.5 * p.m_b * p.g * p.c_z;
    let text = format!(
        "controller = \"lqr\"\nhorizon = {horizon}\nsample_rate = 500.0\noutput_rate = 500.0\n[initial]\nalpha = 0.05\n[lqr]\nspeed = 0.3\nheading = 0.0\ntorque_weight = {}\n",
        1.0 / (largest * largest)
    );
    let mut scenario = from_toml(&text, "builder").unwrap();
    scenario.set_robot(&robot, false).unwrap();
    scenario.runs.remove(0)
}

fn battery() -> Battery {
    Battery {
        full_voltage: 8.4,
        empty_voltage: 6.6,
        capacity: 0.0005,
        internal_resistance: 0.3,
        initial_charge: 0.8,
    }
}

#[test]
fn the_batterys_charge_drawn_is_the_integral_of_the_current_its_windings_carry() {
    let mut with_battery = balboa_lqr(2.0);
    with_battery.simulation.imperfections.battery = Some(battery());
    with_battery.simulation.log_sensors = true;
    let result = run(&with_battery).unwrap();
    let simulation = &with_battery.simulation;
    let plant = simulation.plant().unwrap();
    let Drive::Voltage(motor) = plant.drive else {
        panic!("Balboa is a voltage drive")
    };
    let gear = plant.params.gear_ratio;
    let period = simulation.sample_period;
    // Independently: over each sample, the plant integrated from the sample's
    // state with the voltages the log says the driver held, and the battery's
    // current Σ δ_j i_j with i_j from the emitted motor model's torque,
    // τ_j / (N k_t), by Simpson's rule on 64 sub-steps.
    let samples = &result.samples;
    let mut charge = 0.0;
    for pair in samples.windows(2) {
        let (sample, next) = (&pair[0], &pair[1]);
        let volts = sample.log.unwrap().command;
        let volts = Torques::new(volts[0], volts[1]);
        let duties = [volts[0] / sample.supply, volts[1] / sample.supply];
        let current = |x: &State| {
            let torques = plant.model.torques_from_voltages(&motor, x, &volts);
            (0..2)
                .map(|j| duties[j] * torques[j] / (gear * motor.torque_constant))
                .sum::<f64>()
        };
        let steps = 64;
        let h = period / f64::from(steps);
        let mut x = sample.state;
        let mut rhs = |_: f64, y: &State| plant.derivative(y, &volts);
        for k in 0..steps {
            let t = f64::from(k) * h;
            let mid = rk4(&mut rhs, t, x, t + 0.5 * h, 0.5 * h).unwrap();
            let end = rk4(&mut rhs, t + 0.5 * h, mid, t + h, 0.5 * h).unwrap();
            charge += h / 6.0 * (current(&x) + 4.0 * current(&mid) + current(&end));
            x = end;
        }
        assert!(
            (x - next.state).norm() < 1e-6,
            "the held voltages do not reproduce the next sample: {x} vs {}",
            next.state
        );
    }
    let drawn = result.metrics.charge_drawn_c.unwrap();
    println!("charge drawn {drawn:.6e} C, integrated independently {charge:.6e} C");
    assert!(drawn.abs() > 1e-4, "the run drew no charge: {drawn}");
    assert!(
        (drawn - charge).abs() <= 1e-6 * drawn.abs(),
        "the battery's charge {drawn} differs from the current's integral {charge}"
    );
    // The terminal voltage sagged below the open-circuit voltage at the
    // start while the motors drew current, and stayed positive.
    let b = battery();
    let lowest = result.metrics.min_supply_v.unwrap();
    assert!(
        lowest < b.open_circuit_voltage(0.0) && lowest > 0.0,
        "{lowest}"
    );
}

#[test]
fn a_sagging_battery_lowers_the_voltage_delivered_and_supply_compensation_restores_it() {
    let robot = balboa();
    let mut simulation = balboa_lqr(0.1).simulation;
    let battery = Battery {
        initial_charge: 0.05,
        ..battery()
    };
    simulation.imperfections.battery = Some(battery);
    let state = State::zeros();
    let command = Torques::new(0.02, 0.02);
    let Drive::Voltage(motor) = robot.drive else {
        panic!("Balboa is a voltage drive")
    };
    let ideal = Plant::new(
        simulation.params,
        f64::INFINITY,
        Default::default(),
        robot.drive,
    )
    .unwrap();
    let wanted = ideal.drive_input(&command, &state);
    let plant = simulation.plant().unwrap();
    let measured = battery.open_circuit_voltage(0.0);
    let power = PowerState {
        drawn: 0.0,
        measured_supply: measured,
    };
    let plain = plant.drive(&command, &state, None, &power);
    // At rest the windings carry (δ V)/R_m; the terminal voltage sags.
    assert!(plain.supply < measured);
    let ratio = plain.input[0] / wanted[0];
    println!(
        "nearly flat battery: {:.3} V of {:.3} V nominal; delivered {ratio:.3} of the wanted voltage",
        plain.supply, motor.supply_voltage
    );
    assert!((ratio - plain.supply / motor.supply_voltage).abs() < 1e-12);
    let compensated = plant.with_power(
        None,
        Some(battery),
        Compensation {
            supply: true,
            ..Compensation::default()
        },
    );
    let power = PowerState {
        drawn: 0.0,
        measured_supply: plain.supply,
    };
    let output = compensated.drive(&command, &state, None, &power);
    // Against the supply measured a sample earlier, the voltage the motors
    // get is the wanted one but for the further sag its own larger duty
    // causes: within 0.1 %, where the plain map lost the battery's sag.
    let compensated_error = (output.input[0] / wanted[0] - 1.0).abs();
    let plain_error = (ratio - 1.0).abs();
    println!("delivered/wanted - 1: {plain_error:.3e} plain, {compensated_error:.3e} compensated");
    assert!(compensated_error < 1e-3, "{compensated_error}");
    assert!(compensated_error < 0.01 * plain_error);
}

#[test]
fn a_dead_zone_swallows_small_commands_and_the_firmwares_inverse_delivers_them() {
    let robot = balboa();
    let simulation = balboa_lqr(0.1).simulation;
    let state = {
        let mut x = State::zeros();
        x[state::SPEED] = 0.1;
        x[state::PITCH_RATE] = -0.3;
        x
    };
    for compensate in [false, true] {
        let mut with_zone = simulation;
        with_zone.imperfections.dead_zone = DeadZoneSetting::Fraction(0.3);
        with_zone.compensation.dead_zone = compensate;
        let plant = with_zone.plant().unwrap();
        let ideal = Plant::new(
            simulation.params,
            f64::INFINITY,
            Default::default(),
            robot.drive,
        )
        .unwrap();
        let power = plant.initial_power();
        for command in [0.001, 0.005, -0.01, 0.03] {
            let command = Torques::new(command, -command);
            let output = plant.drive(&command, &state, None, &power);
            // What the motors deliver, through the emitted motor model.
            let delivered = plant.motor_torques(&state, &output.input);
            let wanted = ideal.motor_torques(&state, &ideal.drive_input(&command, &state));
            let duties = ideal.drive_input(&command, &state) / 7.2_f64.max(1e-9);
            if compensate {
                assert!(
                    (delivered - wanted).norm() < 1e-9 * (1.0 + wanted.norm()),
                    "{delivered} vs {wanted}"
                );
            } else if duties.iter().all(|d| d.abs() < 0.3 * 0.5) {
                // Well inside the dead zone, the driver delivers nothing.
                assert_eq!(output.duties, [0.0; 2], "duties {duties}");
            }
        }
    }
    // A torque drive: the same in N m.
    let mut torque = simulation;
    torque.drive = Drive::Torque;
    torque.imperfections.motor_torque_limit = 0.1;
    torque.imperfections.dead_zone = DeadZoneSetting::Torque(0.02);
    let plant = torque.plant().unwrap();
    let power = plant.initial_power();
    let small = plant.drive(&Torques::new(0.019, -0.01), &state, None, &power);
    assert_eq!(small.input, Torques::zeros());
    let big = plant.drive(&Torques::new(0.1, -0.06), &state, None, &power);
    assert!((big.input[0] - 0.1).abs() < 1e-15);
    assert!((big.input[1] + (0.06 - 0.02) * 0.1 / 0.08).abs() < 1e-15);
    torque.compensation.dead_zone = true;
    let plant = torque.plant().unwrap();
    let restored = plant.drive(&Torques::new(0.019, -0.06), &state, None, &power);
    assert!((restored.input - Torques::new(0.019, -0.06)).norm() < 1e-15);
}

#[test]
fn jitter_delays_each_sample_within_its_bound_and_overruns_hold_the_old_command() {
    let mut timed = balboa_lqr(4.0);
    let period = timed.simulation.sample_period;
    let jitter = 0.4 * period;
    timed.simulation.imperfections.timing = LoopTiming {
        jitter,
        overrun_rate: 0.1,
    };
    let result = run(&timed).unwrap();
    let samples = &result.samples[..result.samples.len() - 1];
    let mut late = 0.0_f64;
    for (k, sample) in samples.iter().enumerate() {
        let lateness = sample.time - k as f64 * period;
        assert!(
            (-1e-12..jitter).contains(&lateness),
            "sample {k} is {lateness} s late"
        );
        late = late.max(lateness);
    }
    assert!(
        late > 0.9 * jitter,
        "the latest sample is only {late} s late"
    );
    // Overruns: Binomial(n, 0.1) within 5 standard deviations.
    let n = samples.len() as f64;
    let overruns = result.metrics.overruns as f64;
    let sd = (n * 0.1 * 0.9).sqrt();
    println!("{overruns} overruns of {n} samples, latest sample {late:.2e} s late");
    assert!((overruns - 0.1 * n).abs() < 5.0 * sd, "{overruns} of {n}");
    // The robot still balances with this loop, and a run without the timing
    // differs from it.
    let untimed = run(&balboa_lqr(4.0)).unwrap();
    let (a, b) = (
        result.samples.last().unwrap().state,
        untimed.samples.last().unwrap().state,
    );
    assert!((a - b).norm() > 1e-9);
    assert!(a[state::PITCH].abs() < 0.2);
}

#[test]
fn a_rotated_imu_reads_the_same_vectors_in_its_own_axes() {
    let robot = balboa();
    let model = wip_dynamics::AnyModel::new(&robot.params).unwrap();
    let mut config = wip_sim::sensors::SensorConfig {
        gyro_noise_density: 0.0,
        gyro_bias: [0.0; 3],
        gyro_bias_random_walk: 0.0,
        accelerometer_noise_density: 0.0,
        ..Default::default()
    };
    config.mount = robot.imu;
    let mut x = State::zeros();
    x[state::PITCH] = 0.1;
    x[state::PITCH_RATE] = 0.4;
    x[state::YAW_RATE] = 0.7;
    let acting = Torques::new(0.01, -0.02);
    let read = |rotation| {
        let mut suite = SensorSuite::new(&config, &model, 500.0, &x).with_rotation(rotation);
        suite.read(0.0, &x, &acting).imu.unwrap()
    };
    let aligned = read(None);
    // Upside down about x: y and z reversed.
    let flipped = read(Some(
        *nalgebra::Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0).matrix(),
    ));
    for axis in 0..3 {
        let sign = if axis == 0 { 1.0 } else { -1.0 };
        assert!((flipped.specific_force[axis] - sign * aligned.specific_force[axis]).abs() < 1e-12);
        assert!(
            (flipped.angular_velocity[axis] - sign * aligned.angular_velocity[axis]).abs() < 1e-12
        );
    }
    // Tilted 2° in pitch: the accelerometer's tilt atan2(−f_x, f_z) moves by
    // 2°, and every reading keeps its length.
    let tilt = 2f64.to_radians();
    let tilted = read(Some(
        *nalgebra::Rotation3::from_euler_angles(0.0, tilt, 0.0).matrix(),
    ));
    let angle = |f: &nalgebra::Vector3<f64>| (-f[0]).atan2(f[2]);
    let moved = angle(&tilted.specific_force) - angle(&aligned.specific_force);
    assert!((moved.abs() - tilt).abs() < 1e-12, "moved {moved}");
    assert!((tilted.specific_force.norm() - aligned.specific_force.norm()).abs() < 1e-12);
}

#[test]
fn a_centre_of_mass_off_the_axle_moves_the_plants_balance_point() {
    let mut simulation = balboa_lqr(0.1).simulation;
    let offset = 0.2 * simulation.params.c_z;
    simulation.imperfections.center_of_mass_offset = offset;
    let plant = simulation.plant().unwrap();
    assert_eq!(plant.params.c_x, simulation.params.c_x + offset);
    // The plant rests where tan α = −c_x/c_z, not at α = 0.
    let balance = (-offset / simulation.params.c_z).atan();
    let mut x = State::zeros();
    x[state::PITCH] = balance;
    let rest = plant.model.state_derivative(&x, &Torques::zeros());
    assert!(rest.norm() < 1e-9, "{rest}");
    let upright = plant
        .model
        .state_derivative(&State::zeros(), &Torques::zeros());
    assert!(upright[state::PITCH_RATE].abs() > 1.0);
}

#[test]
fn the_imu_calibration_finds_a_mount_rotation_from_the_simulated_mpu_6050() {
    // The sensors' defaults: the MPU-6050's noise, 0.5 °/s of gyro bias on
    // every axis, its bias random walk and 16-bit readings.
    let robot = balboa();
    let model = wip_dynamics::AnyModel::new(&robot.params).unwrap();
    let config = wip_sim::sensors::SensorConfig {
        mount: robot.imu,
        ..Default::default()
    };
    let rate = 500.0;
    let period = 1.0 / rate;
    let mut worst = 0.0_f64;
    for (roll, pitch, yaw) in [
        (0.0, 2f64.to_radians(), 0.0),
        (3f64.to_radians(), -2f64.to_radians(), 5f64.to_radians()),
        (std::f64::consts::PI, 0.0, 0.0),
        (0.0, 0.0, std::f64::consts::FRAC_PI_2),
        (0.0, 0.0, std::f64::consts::PI),
    ] {
        let mount = *nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw).matrix();
        let mut suite =
            SensorSuite::new(&config, &model, rate, &State::zeros()).with_rotation(Some(mount));
        let (mut force, mut still_rate, mut forward) = (
            nalgebra::Vector3::zeros(),
            nalgebra::Vector3::zeros(),
            nalgebra::Vector3::zeros(),
        );
        // One second still and upright, then half a second tipping forward
        // along α = 0.15 (1 − cos(2π t)) / 2 (the body's own dynamics do not
        // matter to the gyro; the torques hold it on that path).
        let still = 500;
        for k in 0..still + 250 {
            let t = f64::from(k) * period;
            let mut x = State::zeros();
            if k >= still {
                let s = f64::from(k - still) * period;
                x[state::PITCH] = 0.075 * (1.0 - (std::f64::consts::TAU * s).cos());
                x[state::PITCH_RATE] =
                    0.075 * std::f64::consts::TAU * (std::f64::consts::TAU * s).sin();
            }
            if k > 0 {
                suite.advance(&x, period);
            }
            let reading = suite.read(t, &x, &Torques::zeros()).imu.unwrap();
            if k < still {
                force += reading.specific_force / f64::from(still);
                still_rate += reading.angular_velocity / f64::from(still);
            } else {
                forward += reading.angular_velocity / 250.0;
            }
        }
        let found = wip_control::imu_calibration::imu_orientation(
            &force,
            &still_rate,
            &forward,
            robot.params.g,
        )
        .unwrap();
        // The angle of the rotation between the found and the true mount.
        let error = nalgebra::Rotation3::from_matrix(&(found * mount.transpose())).angle();
        worst = worst.max(error);
    }
    println!("worst orientation error {:.3}°", worst.to_degrees());
    assert!(worst < 0.2f64.to_radians(), "{}°", worst.to_degrees());
}

#[test]
fn fig7_with_the_centre_of_mass_a_centimetre_off_parks_only_with_the_balance_point_estimate() {
    use wip_sim::scenario::{fig7, parking_twin};
    let paper = fig7().runs.remove(0);
    let parking = parking_twin(&paper).unwrap();
    let end = |mut run: Run, estimate: bool| {
        run.simulation.imperfections.center_of_mass_offset = 0.01;
        run.simulation.compensation.balance_point = estimate;
        let result = wip_sim::run::run(&run).unwrap();
        let last = result.samples.last().unwrap().state;
        (
            last[state::X_O].hypot(last[state::Y_O]),
            result.metrics.balance_offset_rad,
        )
    };
    let (drifted, _) = end(parking.clone(), false);
    let (parked, offset) = end(parking.clone(), true);
    let (paper_drifted, _) = end(paper.clone(), false);
    let (paper_estimated, _) = end(paper.clone(), true);
    // The balance the plant has: tan α = −c_x/c_z.
    let balance = (-0.01 / parking.simulation.params.c_z).atan();
    let offset = offset.unwrap();
    println!(
        "c_x = 1 cm (balance at {:.3}°): parking law rho(35 s) {drifted:.4} m without the estimate, {parked:.2e} m with it (estimate {:.3}°); paper law {paper_drifted:.3} m without, {paper_estimated:.3} m with",
        balance.to_degrees(),
        offset.to_degrees()
    );
    // The parking law's claim: ρ(35 s) ≤ 0.01 m.
    assert!(
        drifted > 0.01,
        "the offset did not make it drift: {drifted}"
    );
    assert!(parked <= 0.01, "with the estimate it ends {parked} m away");
    // The estimate found the balance: the corrected pitch is the body's less
    // its balance, within 5 % of the balance.
    assert!(
        (offset + balance).abs() < 0.05 * balance.abs(),
        "estimate {offset} rad against a balance at {balance} rad"
    );
}

#[test]
fn the_cascades_twins_of_fig3_collapse_to_one_run_on_a_robot_with_its_own_gains() {
    use wip_sim::controller::{ControllerKind, ControllerSpec};
    use wip_sim::scenario::{cascade_twin, fig3};
    let mut scenario = fig3();
    let twins: Vec<Run> = scenario.runs.iter().filter_map(cascade_twin).collect();
    scenario.runs.extend(twins);
    let robot = balboa();
    scenario.set_robot(&robot, false).unwrap();
    let cascades: Vec<&Run> = scenario
        .runs
        .iter()
        .filter(|r| r.controller.kind() == ControllerKind::Cascade)
        .collect();
    let names: Vec<&str> = cascades.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["fig3-cz"], "{names:?}");
    // Its gains are the robot's own, not Table I's.
    let ControllerSpec::Cascade { gains, .. } = cascades[0].controller else {
        unreachable!()
    };
    let own = wip_control::cascade::CascadeGains::<f64>::for_model(
        &robot.params.paper(),
        gains.pitch_limit,
    );
    assert_eq!(gains, own);
}

#[test]
fn friction_fed_forward_delivers_the_command_net_of_the_axle_friction_on_both_drives() {
    let friction = wip_sim::plant::Friction {
        viscous: 3e-4,
        coulomb: 2e-3,
        coulomb_rate: 0.05,
    };
    let state = {
        let mut x = State::zeros();
        x[state::SPEED] = 0.1;
        x[state::PITCH_RATE] = -0.3;
        x
    };
    let robot = balboa();
    for drive in [Drive::Torque, robot.drive] {
        let plant = |friction_fed_forward: bool| {
            Plant::new(robot.params, f64::INFINITY, friction, drive)
                .unwrap()
                .with_power(
                    None,
                    None,
                    Compensation {
                        friction: friction_fed_forward,
                        ..Compensation::default()
                    },
                )
        };
        for command in [0.004, -0.01, 0.03] {
            let command = Torques::new(command, -0.5 * command);
            // What acts between body and wheels: the motors' and the friction's.
            let acting = |plant: &Plant| {
                let output = plant.drive(&command, &state, None, &plant.initial_power());
                plant.motor_torques(&state, &output.input) + plant.friction_torques(&state)
            };
            let fed = acting(&plant(true));
            let plain = acting(&plant(false));
            assert!(
                (fed - command).norm() < 1e-12,
                "{drive:?}: with the feed-forward {fed:?} for {command:?}"
            );
            assert!(
                (plain - command).norm() > 1e-3,
                "{drive:?}: friction takes its share without it: {plain:?}"
            );
        }
    }
}

#[test]
fn the_parking_law_hunts_around_its_goal_on_a_geared_robots_friction_and_parks_with_the_feed_forward(
) {
    let robot = balboa();
    let text = "controller = \"parking\"\nhorizon = 35.0\nsample_rate = 200.0\n[initial]\nrho = 2.5\nphi = -1.0471975511965976\nv = 0.25\ntheta_dot = 0.1\n[parking]\nalpha_max = 0.08726646259971647\n";
    let mut scenario = from_toml(text, "parking").unwrap();
    scenario.set_robot(&robot, false).unwrap();
    // The realistic set's friction at the Balboa's scale (its stall torque's
    // share of Table I's motors).
    let mut plain = scenario.runs.remove(0);
    plain.simulation.imperfections.friction = wip_sim::plant::Friction {
        viscous: 3.4e-4,
        coulomb: 2.05e-3,
        coulomb_rate: 0.05,
    };
    let mut fed = plain.clone();
    fed.simulation.compensation.friction = true;
    let rho = |setup: &Run| {
        let result = run(setup).unwrap();
        let x = result.samples.last().unwrap().state;
        x[0].hypot(x[1])
    };
    let (hunting, parked) = (rho(&plain), rho(&fed));
    assert!(hunting > 0.01, "friction alone: {hunting} m");
    assert!(parked < 1e-4, "with the feed-forward: {parked} m");
}
