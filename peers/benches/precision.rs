//! Every public function of both models in f32 beside f64, side by side in
//! one run: the `Model` methods a controller calls (the parameter-only values
//! precomputed), at the same state. On this machine (x86-64, SSE2) f32 and
//! f64 arithmetic cost about the same; the figure that matters on a
//! microcontroller with a single-precision FPU only (a Cortex-M4F), where
//! f64 is emulated in software, is the ratio there, which this run cannot
//! show. What it shows is that the f32 code is no slower where both are in
//! hardware.
//!
//! `cargo bench -p wip-peers --bench precision`

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use wip_dynamics::{general, AnyModel, Dynamics, ImuMount, Motor, Real, State, Torques};

/// The paper model at Table I and a general model with every extra term
/// (c_x, I_xz, a geared rotor), in f64 and (parameter-only values computed in
/// f64, rounded once) in f32.
fn models() -> [(&'static str, AnyModel<f64>); 2] {
    let paper = general::Params::from(wip_dynamics::Params::table_i());
    let mut geared = paper;
    geared.c_x = 0.02;
    geared.i_xz = 0.01;
    geared.rotor_inertia = 1e-4;
    geared.gear_ratio = 25.0;
    [
        ("paper", AnyModel::new(&paper).expect("Table I is valid")),
        (
            "general",
            AnyModel::new(&geared).expect("the geared robot is valid"),
        ),
    ]
}

/// The inputs of every function, in `T`.
struct Inputs<T: Real> {
    x: State<T>,
    u: Torques<T>,
    w: Torques<T>,
    mount: ImuMount<T>,
    motor: Motor<T>,
    equilibrium: State<T>,
}

fn inputs<T: Real>(model: &AnyModel<f64>) -> Inputs<T> {
    let x = State::from([0.3, -0.2, 0.7, 0.12, -0.4, 1.3, 0.25]);
    let mut equilibrium = State::zeros();
    equilibrium[3] = model.upright_pitch();
    equilibrium[5] = 0.8;
    let motor = Motor::new(2.0, 0.02, 0.02, 12.0).expect("a valid motor");
    Inputs {
        x: x.map(T::constant),
        u: Torques::new(2.5, -1.5).map(T::constant),
        w: Torques::new(3.0, -4.0).map(T::constant),
        mount: ImuMount::new(0.05, 0.3).expect("a valid mount").cast(),
        motor: motor.cast(),
        equilibrium: equilibrium.map(T::constant),
    }
}

/// Each function of one model in f64 and in f32, side by side in one group.
fn precision(c: &mut Criterion) {
    for (name, model64) in models() {
        let model32 = model64.cast::<f32>();
        let (i64, i32) = (inputs::<f64>(&model64), inputs::<f32>(&model64));
        macro_rules! bench {
            ($function:literal, |$m:ident, $i:ident| $call:expr) => {{
                let mut g = c.benchmark_group(format!("{name} {}", $function));
                g.warm_up_time(Duration::from_millis(300));
                g.measurement_time(Duration::from_secs(1));
                g.bench_function("f64", |b| {
                    b.iter(|| {
                        let ($m, $i) = (black_box(&model64), black_box(&i64));
                        black_box($call)
                    })
                });
                g.bench_function("f32", |b| {
                    b.iter(|| {
                        let ($m, $i) = (black_box(&model32), black_box(&i32));
                        black_box($call)
                    })
                });
                g.finish();
            }};
        }
        bench!("f2", |m, i| m.f2(&i.x));
        bench!("g", |m, i| m.g(&i.x));
        bench!("f2_and_g", |m, i| m.f2_and_g(&i.x));
        bench!("state_derivative", |m, i| m.state_derivative(&i.x, &i.u));
        bench!("jacobians", |m, i| m.jacobians(&i.x, &i.u));
        bench!("state_derivative_and_jacobians", |m, i| m
            .state_derivative_and_jacobians(&i.x, &i.u));
        bench!("linearize", |m, i| m
            .linearize(&i.equilibrium, &Torques::zeros()));
        bench!("d_alpha", |m, i| m.d_alpha(i.x[3]));
        bench!("g_alpha", |m, i| m.g_alpha(i.x[3]));
        bench!("g1_pitch_and_speed", |m, i| m.g1_pitch_and_speed(i.x[3]));
        bench!("f_ss", |m, i| m.f_ss(i.x[3], i.x[6]));
        bench!("v_from_w", |m, i| m.v_from_w(&i.x, &i.w));
        bench!("torques_from_v", |m, i| m.torques_from_v(i.x[3], &i.w));
        bench!("torques_from_w", |m, i| m.torques_from_w(&i.x, &i.w));
        bench!("axle_rates", |m, i| m.axle_rates(&i.x));
        bench!("imu", |m, i| m.imu(&i.mount, &i.x, &i.u));
        bench!("imu_jacobians", |m, i| m
            .imu_jacobians(&i.mount, &i.x, &i.u));
        bench!("imu_and_jacobians", |m, i| m
            .imu_and_jacobians(&i.mount, &i.x, &i.u));
        bench!("total_energy", |m, i| m.total_energy(&i.x));
        bench!("torques_from_voltages", |m, i| m
            .torques_from_voltages(&i.motor, &i.x, &i.w));
        bench!("voltages_from_torques", |m, i| m
            .voltages_from_torques(&i.motor, &i.x, &i.u));
    }
}

criterion_group!(benches, precision);
criterion_main!(benches);
