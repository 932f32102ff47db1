//! The figures' claims: f_ss's curves of Figs. 2 and 6 on the derived
//! function (in floating point on a grid, beside the exact checks of its sign,
//! oddness and monotonicity), the behaviour Figs. 3, 4 and 7 describe on the
//! simulator's runs of their set-ups (`wip_sim`'s built-in scenarios, ideal
//! sensing, f64), and Tables I and II against the values those runs use.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use wip_derive::feedback::Feedback;
use wip_derive::variables::{parameters, Argument, ALPHA, C_Z, R, THETA_DOT};
use wip_derive::Expr;
use wip_sim::controller::ControllerSpec;
use wip_sim::number::significant;
use wip_sim::run::run;
use wip_sim::scenario::{builtin, Run};
use wip_sim::simulate::Sample;

use super::text::row_number;
use super::{claim, message, reading, sentence_of};
use crate::check::{Check, Method, Verdict};

/// Three significant digits.
fn s3(x: f64) -> String {
    significant(x, 3)
}

/// f_ss(α, θ̇) at Table I's values with c_z = `c_z_over_r` R.
struct SteadyAcceleration<'a> {
    f_ss: &'a Expr,
    values: BTreeMap<Argument, f64>,
}

impl<'a> SteadyAcceleration<'a> {
    fn new(feedback: &'a Feedback) -> SteadyAcceleration<'a> {
        let values = parameters()
            .filter(|(p, _)| !p.general_only)
            .map(|(p, v)| (Argument::Var(v), p.table_i))
            .collect();
        SteadyAcceleration {
            f_ss: &feedback.f_ss,
            values,
        }
    }

    fn at(&mut self, c_z_over_r: f64, alpha: f64, yaw_rate: f64) -> Result<f64, String> {
        let r = self.values[&Argument::Var(R)];
        self.values.insert(Argument::Var(C_Z), c_z_over_r * r);
        self.values.insert(Argument::Angle(ALPHA), alpha);
        self.values.insert(Argument::Var(THETA_DOT), yaw_rate);
        self.f_ss.evaluate(&self.values).map_err(message)
    }
}

/// Every figure and table check (the paper model's f_ss).
pub fn checks(feedback: &Feedback) -> Result<Vec<Check>, String> {
    let mut f_ss = SteadyAcceleration::new(feedback);
    let fig3 = runs(&builtin::fig3())?;
    let fig4 = runs(&builtin::fig4())?;
    let fig7 = runs(&builtin::fig7())?;
    Ok(vec![
        fig2_sign(&mut f_ss)?,
        linear_near_zero(&mut f_ss)?,
        fig6_f_max(&mut f_ss)?,
        fig3_setup(&fig3)?,
        fig3_oscillation(&fig3)?,
        fig3_stop_time(&fig3, sentence_of("prose.fig3.stop_time")?.printed)?,
        fig4_setup(&fig4)?,
        fig4_conservative(&fig4)?,
        fig4_higher_limit(&fig4)?,
        fig7_setup(&fig7)?,
        fig7_rho(&fig7)?,
        fig7_at_rest(&fig7)?,
        fig7_pitch(&fig7, sentence_of("prose.fig7.pitch")?.printed)?,
        table_i(&fig3, &fig4)?,
        table_ii(&fig7)?,
    ])
}

/// A run of a figure and its samples.
pub struct Ran {
    /// The run's settings.
    pub run: Run,
    /// Its samples.
    pub samples: Vec<Sample>,
}

/// Runs every run of a built-in scenario.
pub fn runs(scenario: &wip_sim::scenario::Scenario) -> Result<Vec<Ran>, String> {
    scenario
        .runs
        .iter()
        .map(|r| {
            run(r)
                .map(|result| Ran {
                    run: r.clone(),
                    samples: result.samples,
                })
                .map_err(|e| format!("the simulator's run {} failed: {e}", r.name))
        })
        .collect()
}

/// Fig. 2: f_ss(α) for c_z from −0.75 R to 10 R has the sign of c_z α and
/// vanishes only at α = 0 (and everywhere at c_z = 0).
fn fig2_sign(f: &mut SteadyAcceleration<'_>) -> Result<Check, String> {
    let mut wrong = Vec::new();
    let mut smallest: f64 = f64::INFINITY;
    let mut curves = 0;
    for step in -15..=200 {
        let c = f64::from(step) * 0.05;
        if step == 0 {
            continue;
        }
        curves += 1;
        for half_degree in 1..180 {
            let alpha = f64::from(half_degree) * PI / 360.0;
            let value = f.at(c, alpha, 0.0)?;
            let mirrored = f.at(c, -alpha, 0.0)?;
            if value * c <= 0.0 || mirrored * c >= 0.0 {
                wrong.push(format!(
                    "c_z = {c} R at {} deg",
                    f64::from(half_degree) / 2.0
                ));
            }
            smallest = smallest.min((value / alpha).abs());
        }
    }
    let at_zero = f.at(1.0, 0.0, 0.0)?.abs() + f.at(-0.75, 0.0, 0.0)?.abs();
    let flat = (1..180).try_fold(0.0f64, |m, h| {
        Ok::<_, String>(m.max(f.at(0.0, f64::from(h) * PI / 360.0, 0.0)?.abs()))
    })?;
    let holds = wrong.is_empty() && at_zero == 0.0 && flat == 0.0;
    Ok(claim(
        "prose.fig2.sign",
        "Fig. 2",
        "Fig. 2's curves: f_ss(alpha_r) on (-pi/2, pi/2) for c_z from -0.75 R to 10 R, of one sign on each side of 0 (the sign of c_z), zero only at alpha_r = 0, identically zero for c_z = 0",
    )?
    .statement(
        format!(
            "at Table I's values, {curves} curves (c_z = -0.75 R to 10 R in steps of 0.05 R, without 0) at alpha in 0.5 deg steps on (-90, 90) deg: alpha f_ss has the sign of c_z at every point ({} exceptions{}), |f_ss/alpha| >= {} m/s^2/rad; f_ss(0) = {at_zero}; at c_z = 0 the largest |f_ss| is {flat}. So the dotted (negative c_z) curves have the opposite sign, and they are the ones that are not monotonic (V.f_ss_monotone)",
            wrong.len(),
            wrong.first().map_or(String::new(), |w| format!(", first {w}")),
            s3(smallest)
        ),
        holds,
        Method::Numeric,
    ))
}

/// Section V: "for a considerable range of α's near zero, the behavior is
/// linear": where f_ss stays within 5 % of its tangent at 0, for Table I's
/// c_z = R and 3R, against α_m = 20° of Figs. 3 and 4.
fn linear_near_zero(f: &mut SteadyAcceleration<'_>) -> Result<Check, String> {
    let mut parts = Vec::new();
    let mut narrowest = f64::INFINITY;
    for c in [1.0, 3.0] {
        let slope = f.at(c, 1e-6, 0.0)? / 1e-6;
        let mut linear_to = 0.0;
        for tenth in 1..900 {
            let alpha = f64::from(tenth) * PI / 1800.0;
            let value = f.at(c, alpha, 0.0)?;
            if (value - slope * alpha).abs() > 0.05 * (slope * alpha).abs() {
                break;
            }
            linear_to = f64::from(tenth) / 10.0;
        }
        narrowest = narrowest.min(linear_to);
        parts.push(format!(
            "c_z = {c} R: slope {} m/s^2/rad at 0, within 5 % of it up to {linear_to} deg",
            s3(slope)
        ));
    }
    let alpha_m_degrees = 20.0;
    Ok(claim(
        "prose.f_ss_linear",
        "V",
        "f_ss is linear for a considerable range of alpha near zero (taken as: within 5 % of its tangent at 0 over the 20 deg pitch limit alpha_m of Figs. 3 and 4)",
    )?
    .statement(
        format!("{}; alpha_m = {alpha_m_degrees} deg", parts.join("; ")),
        narrowest >= alpha_m_degrees,
        Method::Numeric,
    ))
}

/// Fig. 6 and Section VI-B: with c_z = 2R and α_max = 5°, |f_ss(α, 0)| ≤
/// f_max = f_ss(α_max, 0) on |α| ≤ α_max, reached at ±α_max; at θ̇ ≠ 0 the
/// range is wider.
fn fig6_f_max(f: &mut SteadyAcceleration<'_>) -> Result<Check, String> {
    let c = 2.0;
    let alpha_max = PI / 36.0;
    let f_max = f.at(c, alpha_max, 0.0)?;
    let minus = f.at(c, -alpha_max, 0.0)?;
    let mut largest: f64 = 0.0;
    for step in -100..=100 {
        largest = largest.max(f.at(c, alpha_max * f64::from(step) / 100.0, 0.0)?.abs());
    }
    let mut wider = true;
    let mut at_yaw = Vec::new();
    for yaw_rate in [0.5, 1.0, 2.0] {
        let value = f.at(c, alpha_max, yaw_rate)?;
        wider &= value > f_max;
        at_yaw.push(format!("{} at theta' = {yaw_rate} rad/s", s3(value)));
    }
    let holds = f_max > 0.0
        && (minus + f_max).abs() <= 1e-12 * f_max
        && largest <= f_max * (1.0 + 1e-12)
        && wider;
    Ok(claim(
        "prose.fig6.f_max",
        "Fig. 6",
        "Fig. 6: with alpha_max marked, |f_ss(alpha_r, theta' = 0)| <= f_max on |alpha_r| <= alpha_max, f_max reached at +-alpha_max, and the range wider for theta' != 0",
    )?
    .statement(
        format!(
            "c_z = 2R (Table II), alpha_max = 5 deg: f_max = f_ss(alpha_max, 0) = {} m/s^2, f_ss(-alpha_max, 0) = {}; the largest |f_ss| on 201 points of [-alpha_max, alpha_max] is {}; f_ss(alpha_max, theta') = {}",
            s3(f_max),
            s3(minus),
            s3(largest),
            at_yaw.join(", ")
        ),
        holds,
        Method::Numeric,
    ))
}

fn speed(s: &Sample) -> f64 {
    s.state[5]
}

fn pitch(s: &Sample) -> f64 {
    s.state[3]
}

/// The time after which |x − target| stays within `band`, s.
fn settled_after(
    samples: &[Sample],
    value: impl Fn(&Sample) -> f64,
    target: f64,
    band: f64,
) -> f64 {
    samples
        .iter()
        .rev()
        .find(|s| (value(s) - target).abs() > band)
        .map_or(0.0, |s| s.time)
}

fn velocity_setup(ran: &Ran) -> Option<(f64, f64, f64)> {
    match ran.run.controller {
        ControllerSpec::Velocity {
            alpha_m, target, ..
        } => Some((alpha_m, target.speed, target.heading)),
        _ => None,
    }
}

/// The caption's set-up of Fig. 3 against the simulator's: v_d = 0, θ_d = π/6
/// (printed 0.52), c_z = R and 3R, α_m = π/9 (20°), v(t₀) = 1 m/s, θ(t₀) = 0,
/// α(t₀) = π/18 (10°).
fn fig3_setup(runs: &[Ran]) -> Result<Check, String> {
    let mut parts = Vec::new();
    let mut holds = runs.len() == 2;
    for (ran, c) in runs.iter().zip([1.0, 3.0]) {
        let p = &ran.run.simulation.params;
        let x = &ran.run.initial;
        let ok = velocity_setup(ran).is_some_and(|(alpha_m, v_d, theta_d)| {
            alpha_m == PI / 9.0 && v_d == 0.0 && theta_d == PI / 6.0
        }) && p.c_z == c * p.r
            && x[5] == 1.0
            && x[2] == 0.0
            && x[3] == PI / 18.0;
        holds &= ok;
        parts.push(format!("{}: {ok}", ran.run.name));
    }
    // The caption's decimals: π/6 = 0.52, π/9 = 20°, π/18 = 10°.
    let decimals = ((PI / 6.0) * 100.0).round() / 100.0 == 0.52
        && (PI / 9.0).to_degrees().round() == 20.0
        && (PI / 18.0).to_degrees().round() == 10.0;
    Ok(claim(
        "prose.fig3.setup",
        "Fig. 3",
        "Fig. 3's set-up: a stop command v_d = 0, theta_d = pi/6 = 0.52 from v = 1 m/s, theta = 0, alpha = pi/18 = 10 deg, for c_z = R and 3R with alpha_m = pi/9 = 20 deg (Table I)",
    )?
    .statement(
        format!("the simulator's fig3 runs have this set-up: {}; pi/6 = {}, pi/9 = {} deg, pi/18 = {} deg: {decimals}", parts.join(", "), s3(PI / 6.0), s3((PI / 9.0).to_degrees()), s3((PI / 18.0).to_degrees())),
        holds && decimals,
        Method::Simulation,
    ))
}

/// The amplitude of v's oscillation after it first reaches the target:
/// max − min of v from then on.
fn oscillation_after_first_crossing(samples: &[Sample], target: f64) -> f64 {
    let start = samples.first().map_or(0.0, speed) - target;
    let crossing = samples
        .iter()
        .position(|s| (speed(s) - target) * start <= 0.0)
        .unwrap_or(samples.len());
    let rest = &samples[crossing..];
    let (low, high) = rest
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
            (l.min(speed(s)), h.max(speed(s)))
        });
    if rest.is_empty() {
        0.0
    } else {
        high - low
    }
}

/// Section V-C: "A higher c_z shows higher oscillation amplitudes in v
/// before settling down."
fn fig3_oscillation(runs: &[Ran]) -> Result<Check, String> {
    let amplitudes: Vec<f64> = runs
        .iter()
        .map(|r| oscillation_after_first_crossing(&r.samples, 0.0))
        .collect();
    let holds = amplitudes.len() == 2 && amplitudes[1] > amplitudes[0];
    Ok(claim(
        "prose.fig3.oscillation",
        "V-C",
        "in Fig. 3 the higher c_z gives the larger oscillation of v before it settles",
    )?
    .statement(
        format!(
            "the peak-to-peak swing of v after it first reaches 0: {} m/s for c_z = R, {} m/s for c_z = 3R",
            significant(amplitudes.first().copied().unwrap_or(f64::NAN), 4),
            significant(amplitudes.get(1).copied().unwrap_or(f64::NAN), 4)
        ),
        holds,
        Method::Simulation,
    ))
}

/// Section V-C: "The controller was able to stop the vehicle in about 15 s":
/// |v| within 2 % of the initial 1 m/s, from the printed time within ±25 %.
pub fn fig3_stop_time(runs: &[Ran], printed: &str) -> Result<Check, String> {
    let stated = reading::number_after(printed, "about")
        .ok_or_else(|| "the stop-time sentence has no number".to_string())?;
    let times: Vec<f64> = runs
        .iter()
        .map(|r| settled_after(&r.samples, speed, 0.0, 0.02))
        .collect();
    let holds = !times.is_empty() && times.iter().all(|t| (t - stated).abs() <= 0.25 * stated);
    Ok(claim(
        "prose.fig3.stop_time",
        "V-C",
        "in Fig. 3 the vehicle stops (|v| <= 2 % of its initial 1 m/s) in about the printed time (within 25 %)",
    )?
    .statement(
        format!(
            "|v| stays below 0.02 m/s from {} s (c_z = R) and {} s (c_z = 3R); printed: about {stated} s",
            s3(times.first().copied().unwrap_or(f64::NAN)),
            s3(times.get(1).copied().unwrap_or(f64::NAN))
        ),
        holds,
        Method::Simulation,
    ))
}

/// Fig. 4's caption and Section V-C: v_d = 7 m/s, θ_d = π/6 (0.52) from rest,
/// α_m = π/9 (20°) and π/4 (45°).
fn fig4_setup(runs: &[Ran]) -> Result<Check, String> {
    let mut parts = Vec::new();
    let mut holds = runs.len() == 2;
    for (ran, alpha_m) in runs.iter().zip([PI / 9.0, PI / 4.0]) {
        let ok = velocity_setup(ran)
            .is_some_and(|(a, v_d, theta_d)| a == alpha_m && v_d == 7.0 && theta_d == PI / 6.0)
            && ran.run.initial.iter().all(|x| *x == 0.0);
        holds &= ok;
        parts.push(format!("{}: {ok}", ran.run.name));
    }
    let decimals =
        (PI / 4.0).to_degrees().round() == 45.0 && (PI / 9.0).to_degrees().round() == 20.0;
    Ok(claim(
        "prose.fig4.setup",
        "Fig. 4",
        "Fig. 4's set-up: a step command v_d = 7 m/s, theta_d = pi/6 = 0.52 from rest, for alpha_m = pi/9 = 20 deg and pi/4 = 45 deg",
    )?
    .statement(
        format!("the simulator's fig4 runs have this set-up: {}; pi/4 = {} deg: {decimals}", parts.join(", "), s3((PI / 4.0).to_degrees())),
        holds && decimals,
        Method::Simulation,
    ))
}

fn largest_pitch(samples: &[Sample]) -> f64 {
    samples.iter().map(|s| pitch(s).abs()).fold(0.0, f64::max)
}

/// Section V-C: "the controller follows the limits rather conservatively":
/// the largest |α| of each Fig. 4 run stays below its α_m.
fn fig4_conservative(runs: &[Ran]) -> Result<Check, String> {
    let mut parts = Vec::new();
    let mut holds = !runs.is_empty();
    for ran in runs {
        let alpha_m = velocity_setup(ran).map_or(f64::NAN, |s| s.0);
        let peak = largest_pitch(&ran.samples);
        holds &= peak < alpha_m;
        parts.push(format!(
            "alpha_m = {} deg: largest |alpha| {} deg ({} of it)",
            s3(alpha_m.to_degrees()),
            s3(peak.to_degrees()),
            s3(peak / alpha_m)
        ));
    }
    Ok(claim(
        "prose.fig4.conservative",
        "V-C",
        "in Fig. 4 the pitch stays inside its limit alpha_m, with room to spare",
    )?
    .statement(parts.join("; "), holds, Method::Simulation))
}

/// Section V-C: "A higher α_m leads to quicker acceleration but also more
/// oscillation in v and hence the settling time is increased."
fn fig4_higher_limit(runs: &[Ran]) -> Result<Check, String> {
    let measure = |ran: &Ran| {
        let reach = ran
            .samples
            .iter()
            .find(|s| speed(s) >= 0.9 * 7.0)
            .map_or(f64::INFINITY, |s| s.time);
        let overshoot = ran
            .samples
            .iter()
            .map(speed)
            .fold(f64::NEG_INFINITY, f64::max)
            - 7.0;
        let settle = settled_after(&ran.samples, speed, 7.0, 0.14);
        (reach, overshoot, settle)
    };
    let [low, high] = [0, 1].map(|i| runs.get(i).map_or((f64::NAN, f64::NAN, f64::NAN), measure));
    let quicker = high.0 < low.0;
    let more = high.1 > low.1;
    let longer = high.2 > low.2;
    Ok(claim(
        "prose.fig4.higher_limit",
        "V-C",
        "in Fig. 4 the higher alpha_m accelerates sooner, oscillates more in v and settles later",
    )?
    .statement(
        format!(
            "to 90 % of 7 m/s: {} s (20 deg), {} s (45 deg): sooner {quicker}; overshoot of v: {} m/s, {} m/s: more {more}; |v - 7| within 2 % from {} s, {} s: later {longer}",
            s3(low.0), s3(high.0), s3(low.1), s3(high.1), s3(low.2), s3(high.2)
        ),
        quicker && more && longer,
        Method::Simulation,
    ))
}

fn rho(s: &Sample) -> f64 {
    s.state[0].hypot(s.state[1])
}

/// Fig. 7's caption and Section VI-D, with Table II: 35 s from ρ(0) = 2.5.
fn fig7_setup(runs: &[Ran]) -> Result<Check, String> {
    let ran = runs.first().ok_or_else(|| "fig7 has no run".to_string())?;
    let stated =
        reading::first_number(sentence_of("prose.fig7.setup")?.printed).unwrap_or(f64::NAN);
    let horizon = ran.run.simulation.horizon;
    let start = ran.samples.first().map_or(f64::NAN, rho);
    let holds = horizon == stated && (start - 2.5).abs() < 1e-12;
    Ok(claim(
        "prose.fig7.setup",
        "Fig. 7",
        "Fig. 7 plots 35 s of the position controller from rho(0) = 2.5 m",
    )?
    .statement(
        format!(
            "the simulator's fig7 run: horizon {horizon} s (printed {stated} s), rho(0) = {} m",
            s3(start)
        ),
        holds,
        Method::Simulation,
    ))
}

/// Section VI-B and Fig. 7: ρ decays with initial oscillations, bounded by a
/// ρ_m above ρ(t₀), converging to zero.
fn fig7_rho(runs: &[Ran]) -> Result<Check, String> {
    let ran = runs.first().ok_or_else(|| "fig7 has no run".to_string())?;
    let start = ran.samples.first().map_or(f64::NAN, rho);
    let end = ran.samples.last().map_or(f64::NAN, rho);
    let peak = ran.samples.iter().map(rho).fold(0.0, f64::max);
    let rho_m = match ran.run.controller {
        ControllerSpec::Position { rho_max, .. } => rho_max,
        _ => f64::NAN,
    };
    let last_five: Vec<&Sample> = ran
        .samples
        .iter()
        .filter(|s| s.time >= ran.run.simulation.horizon - 5.0)
        .collect();
    let decreasing_at_end = last_five.windows(2).all(|w| rho(w[1]) <= rho(w[0]));
    let rises_first = peak > start;
    let holds = end < start && peak < rho_m && decreasing_at_end;
    Ok(claim(
        "prose.fig7.rho",
        "VI-B",
        "rho decays with initial oscillations and stays below some rho_m > rho(t0), converging to zero (Fig. 7)",
    )?
    .statement(
        format!(
            "rho(0) = {} m, largest rho {} m (it first grows: {rises_first}), rho_m = {} m, rho(35 s) = {} m, decreasing over the last 5 s: {decreasing_at_end}",
            s3(start), s3(peak), s3(rho_m), s3(end)
        ),
        holds,
        Method::Simulation,
    ))
}

/// Section VI-D: "They take the vehicle … to the origin at rest": within 1 cm
/// of it and below 1 mm/s at the end of the plotted 35 s.
fn fig7_at_rest(runs: &[Ran]) -> Result<Check, String> {
    let ran = runs.first().ok_or_else(|| "fig7 has no run".to_string())?;
    let last = ran
        .samples
        .last()
        .ok_or_else(|| "fig7 has no samples".to_string())?;
    let (end_rho, end_speed) = (rho(last), speed(last).abs());
    let start = ran.samples.first().map_or(f64::NAN, rho);
    let holds = end_rho <= 0.01 && end_speed <= 0.001;
    let mut check = claim(
        "prose.fig7.at_rest",
        "VI-D",
        "the controllers take the vehicle from rho(0) = 2.5 to the origin at rest (within 1 cm, below 1 mm/s, at the end of Fig. 7's 35 s)",
    )?
    .statement(
        format!("at {} s: rho = {} m ({} of rho(0)), |v| = {} m/s", last.time, s3(end_rho), s3(end_rho / start), s3(end_speed)),
        holds,
        Method::Simulation,
    );
    if !holds && end_rho < start {
        check.verdict = Verdict::Differs;
        check.correction = Some(format!(
            "in the 35 s plotted the vehicle gets to rho = {} m of the origin, still moving at {} m/s: it approaches the origin (rho decreasing, prose.fig7.rho) and reaches it only asymptotically, not within the figure",
            s3(end_rho),
            s3(end_speed)
        ));
    }
    Ok(check)
}

/// Section VI-D: "During this motion, the vehicle pitch motion is restricted
/// to ±5°."
pub fn fig7_pitch(runs: &[Ran], printed: &str) -> Result<Check, String> {
    let ran = runs.first().ok_or_else(|| "fig7 has no run".to_string())?;
    let stated = reading::number_after(printed, "\\pm")
        .ok_or_else(|| "the pitch sentence has no bound".to_string())?;
    let peak = largest_pitch(&ran.samples).to_degrees();
    Ok(claim(
        "prose.fig7.pitch",
        "VI-D",
        "in Fig. 7 the pitch stays within the printed bound",
    )?
    .statement(
        format!("largest |alpha| {} deg; printed +-{stated} deg", s3(peak)),
        peak <= stated,
        Method::Simulation,
    ))
}

/// A row's number against the simulator's value.
fn compare(
    out: &mut Vec<String>,
    table: &str,
    index: usize,
    label: &str,
    value: f64,
) -> Result<bool, String> {
    let printed = row_number(table, index)?;
    let same = (printed - value).abs() <= 1e-9 * value.abs().max(1.0);
    out.push(format!("{label} {printed} (simulator {value}): {same}"));
    Ok(same)
}

/// Table I against the parameters and gains of the simulator's Figs. 3 and 4.
fn table_i(fig3: &[Ran], fig4: &[Ran]) -> Result<Check, String> {
    let first = fig3.first().ok_or_else(|| "fig3 has no run".to_string())?;
    let p = &first.run.simulation.params;
    let gains = match first.run.controller {
        ControllerSpec::Velocity { gains, alpha_m, .. } => Some((gains, alpha_m)),
        _ => None,
    };
    let (gains, alpha_m) =
        gains.ok_or_else(|| "fig3 does not run the velocity controller".to_string())?;
    let mut out = Vec::new();
    let mut holds = true;
    for (index, label, value) in [
        (0, "M_b", p.m_b),
        (1, "M_w", p.m_w),
        (2, "R", p.r),
        (4, "b", p.b),
        (5, "I_xx", p.i_xx),
        (6, "I_yy", p.i_yy),
        (7, "I_zz", p.i_zz),
        (8, "I_wa", p.i_wa),
        (9, "I_wd", p.i_wd),
        (11, "k_q", gains.k_q),
        (12, "k_qv", gains.k_qv),
        (13, "k_a", gains.k_a),
        (14, "k_av", gains.k_av),
        (15, "k_r", gains.k_r),
        (17, "k_hat", gains.k_hat),
    ] {
        holds &= compare(&mut out, "Table I", index, label, value)?;
    }
    // c_z: R, 3R; α_m: π/9, π/4; k_v = 10/α_m⁴.
    let c_z: Vec<f64> = fig3
        .iter()
        .map(|r| r.run.simulation.params.c_z / r.run.simulation.params.r)
        .collect();
    let alpha_ms: Vec<f64> = fig4
        .iter()
        .filter_map(velocity_setup)
        .map(|s| s.0)
        .collect();
    let symbolic = c_z == [1.0, 3.0]
        && alpha_ms == [PI / 9.0, PI / 4.0]
        && (gains.k_v * alpha_m.powi(4) - 10.0).abs() < 1e-9;
    out.push(format!(
        "c_z = {c_z:?} R, alpha_m = {alpha_ms:?}, k_v alpha_m^4 = {}: {symbolic}",
        s3(gains.k_v * alpha_m.powi(4))
    ));
    Ok(claim(
        "prose.table_i",
        "Table I",
        "Table I lists the values the simulations of Section V use",
    )?
    .statement(out.join("; "), holds && symbolic, Method::Simulation))
}

/// Table II against the parameters, gains and start of the simulator's Fig. 7.
fn table_ii(fig7: &[Ran]) -> Result<Check, String> {
    let ran = fig7.first().ok_or_else(|| "fig7 has no run".to_string())?;
    let p = &ran.run.simulation.params;
    let ControllerSpec::Position {
        gains, alpha_max, ..
    } = ran.run.controller
    else {
        return Err("fig7 does not run the position controller".into());
    };
    let x = &ran.run.initial;
    let (rho0, phi0) = (x[0].hypot(x[1]), x[1].atan2(x[0]));
    let mut out = Vec::new();
    let mut holds = true;
    for (index, label, value) in [
        (2, "k_a", gains.k_a),
        (3, "k_av", gains.k_av),
        (4, "k_w", gains.k_w),
        (5, "k_v", gains.k_v),
        (6, "epsilon", gains.epsilon),
        (8, "alpha(t0)", x[3]),
        (9, "alpha'(t0)", x[4]),
        (10, "v(t0)", x[5]),
        (11, "theta(t0)", x[2]),
        (13, "rho(t0)", rho0),
        (14, "theta'(t0)", x[6]),
    ] {
        holds &= compare(&mut out, "Table II", index, label, value)?;
    }
    let symbolic = (p.c_z - 2.0 * p.r).abs() < 1e-12
        && alpha_max == PI / 36.0
        && (phi0 + PI / 3.0).abs() < 1e-12;
    out.push(format!(
        "c_z = {} R, alpha_max = pi/{}, phi(t0) = {} rad: {symbolic}",
        p.c_z / p.r,
        s3(PI / alpha_max),
        s3(phi0)
    ));
    Ok(claim(
        "prose.table_ii",
        "Table II",
        "Table II lists the values the simulation of Section VI uses",
    )?
    .statement(out.join("; "), holds && symbolic, Method::Simulation))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_altered_figure_sentence_changes_the_verdict() {
        // The pitch bound and the stop time are read off the sentences: print
        // another number and the same runs contradict it.
        let fig7 = runs(&builtin::fig7()).unwrap();
        let printed = sentence_of("prose.fig7.pitch").unwrap().printed;
        assert_eq!(
            fig7_pitch(&fig7, printed).unwrap().verdict,
            Verdict::Matches
        );
        let altered = printed.replace("\\pm 5", "\\pm 1");
        assert_ne!(altered, printed);
        assert_eq!(fig7_pitch(&fig7, &altered).unwrap().verdict, Verdict::Fails);
        let fig3 = runs(&builtin::fig3()).unwrap();
        let printed = sentence_of("prose.fig3.stop_time").unwrap().printed;
        let as_printed = fig3_stop_time(&fig3, printed).unwrap();
        let altered = printed.replace("about 15 s", "about 50 s");
        assert_ne!(altered, printed);
        let check = fig3_stop_time(&fig3, &altered).unwrap();
        assert_eq!(check.verdict, Verdict::Fails, "{check:#?}");
        assert_ne!(as_printed.derived, String::new());
    }
}
