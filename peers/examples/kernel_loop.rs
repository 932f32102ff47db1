//! Calls one of the kernels benchmark's functions a given number of times at
//! its point (`benches/kernels.rs`), so that an instruction counter can count
//! a call: `valgrind --tool=callgrind` counts the same total for the same
//! binary and arguments whatever else the machine is doing, and the
//! difference between 20000 and 10000 calls, divided by 10000, is one call
//! without the setup.
//!
//! `cargo build --release -p wip-peers --example kernel_loop`, then
//! `valgrind --tool=callgrind target/release/examples/kernel_loop FUNCTION CALLS`
//! with FUNCTION one of `g`, `Model::g`, `sympy::g`, `f2`, `Model::f2`,
//! `sympy::f2`, `f2_and_g`, `Model::f2_and_g` and `sympy::f2_and_g` (SymPy's
//! functions called as the benchmark calls them: with the sine and cosine of
//! α computed by their caller, the cosine alone for g).

use std::hint::black_box;
use std::process::ExitCode;

use wip_dynamics::{Model, Params, State};
use wip_peers::sympy;

const FUNCTIONS: &str =
    "g, Model::g, sympy::g, f2, Model::f2, sympy::f2, f2_and_g, Model::f2_and_g or sympy::f2_and_g";

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let (name, calls) = match arguments.as_slice() {
        [name, calls] => (name.as_str(), calls),
        _ => {
            eprintln!("usage: kernel_loop FUNCTION CALLS (FUNCTION: {FUNCTIONS})");
            return ExitCode::FAILURE;
        }
    };
    let calls: u64 = match calls.parse() {
        Ok(n) if n >= 1 => n,
        _ => {
            eprintln!("CALLS is {calls:?}: a whole number of at least 1 is accepted");
            return ExitCode::FAILURE;
        }
    };
    // The benchmark's point.
    let p = Params::table_i();
    let x = State::from([0.3, -0.2, 0.7, 0.12, -0.4, 1.3, 0.25]);
    let model = match Model::new(&p) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("Table I: {e}");
            return ExitCode::FAILURE;
        }
    };
    let sympy_arguments = |x: &State| {
        let (s, c) = x[3].sin_cos();
        (s, c, x[4], x[5], x[6])
    };
    let call: Box<dyn Fn()> = match name {
        "g" => Box::new(|| {
            black_box(wip_dynamics::g(black_box(&p), black_box(&x)));
        }),
        "Model::g" => Box::new(|| {
            black_box(black_box(&model).g(black_box(&x)));
        }),
        "sympy::g" => Box::new(|| {
            black_box(sympy::g(
                black_box(&p),
                0.0,
                black_box(&x)[3].cos(),
                0.0,
                0.0,
                0.0,
            ));
        }),
        "f2" => Box::new(|| {
            black_box(wip_dynamics::f2(black_box(&p), black_box(&x)));
        }),
        "Model::f2" => Box::new(|| {
            black_box(black_box(&model).f2(black_box(&x)));
        }),
        "sympy::f2" => Box::new(|| {
            let (s, c, ad, v, td) = sympy_arguments(black_box(&x));
            black_box(sympy::f2(black_box(&p), s, c, ad, v, td));
        }),
        "f2_and_g" => Box::new(|| {
            black_box(wip_dynamics::f2_and_g(black_box(&p), black_box(&x)));
        }),
        "Model::f2_and_g" => Box::new(|| {
            black_box(black_box(&model).f2_and_g(black_box(&x)));
        }),
        "sympy::f2_and_g" => Box::new(|| {
            let (s, c, ad, v, td) = sympy_arguments(black_box(&x));
            black_box(sympy::f2_and_g(black_box(&p), s, c, ad, v, td));
        }),
        _ => {
            eprintln!("FUNCTION is {name:?}: {FUNCTIONS} is accepted");
            return ExitCode::FAILURE;
        }
    };
    for _ in 0..calls {
        call();
    }
    println!("{name}: {calls} calls");
    ExitCode::SUCCESS
}
