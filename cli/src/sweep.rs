//! `wip simulate position-sweep`: both position laws from many starts.
//!
//! The starts are drawn from the seed alone (ChaCha8): ρ₀ uniform in
//! [0.5, 5] m, the polar angle φ₀ and the heading θ₀ uniform in [−π, π), the
//! robot upright and at rest, on Fig. 7's robot (c_z = 2R, α_max = 5°,
//! 200 Hz) for 60 s. The paper's law gets the k_Σ of its feasibility rule for
//! ρ_m = 1.1 ρ₀ (as `fig7`), the parking law its default gains. A start
//! *reaches* the goal when ρ < 0.05 m at every sample from some time on
//! (before the 60 s horizon); a run that falls, diverges or is stopped by an
//! error is reported with its reason.

use core::f64::consts::PI;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use wip_dynamics::State;

use crate::output::{
    bytes_writer, panel, register_font, write_files_atomically, Curve, OutputError, Writer,
    RUN_COLORS,
};
use crate::robustness::rows::csv_number;
use crate::robustness::{controller_name, PAPER, PARKING};
use crate::statistics::{csv_safe, spread};
use wip_sim::controller::ControllerSpec;
use wip_sim::run::run_observed;
use wip_sim::scenario::{
    fig7, position_gains, with_parking_law, Run, DEFAULT_SIGMA, FIG7_ALPHA_MAX, RHO_MAX_FACTOR,
};

/// The horizon of each run, s.
pub const SWEEP_HORIZON: f64 = 60.0;
/// The distance a start must stay below, m.
pub const REACH_DISTANCE: f64 = 0.05;
/// The range of ρ₀, m.
pub const RHO_RANGE: (f64, f64) = (0.5, 5.0);

/// One start of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Start {
    /// Its index.
    pub index: usize,
    /// ρ₀, m.
    pub rho: f64,
    /// φ₀, rad.
    pub phi: f64,
    /// θ₀, rad.
    pub theta: f64,
}

/// A uniform number in [0, 1).
fn unit(generator: &mut ChaCha8Rng) -> f64 {
    (generator.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// The `count` starts of the seed.
#[must_use]
pub fn starts(seed: u64, count: usize) -> Vec<Start> {
    let mut generator = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|index| {
            let rho = RHO_RANGE.0 + (RHO_RANGE.1 - RHO_RANGE.0) * unit(&mut generator);
            let phi = -PI + 2.0 * PI * unit(&mut generator);
            let theta = -PI + 2.0 * PI * unit(&mut generator);
            Start {
                index,
                rho,
                phi,
                theta,
            }
        })
        .collect()
}

/// The two runs of a start: the paper's law and the parking law.
#[must_use]
pub fn runs_of(start: &Start) -> [Run; 2] {
    let mut paper = fig7().runs.remove(0);
    paper.name = format!("start-{}", start.index);
    paper.simulation.horizon = SWEEP_HORIZON;
    paper.simulation.output_stride = usize::MAX;
    paper.initial = State::from([
        start.rho * start.phi.cos(),
        start.rho * start.phi.sin(),
        start.theta,
        0.0,
        0.0,
        0.0,
        0.0,
    ]);
    if let ControllerSpec::Position {
        ref mut gains,
        alpha_max,
        ref mut rho_max,
    } = paper.controller
    {
        *rho_max = RHO_MAX_FACTOR * start.rho;
        *gains = position_gains(
            &paper.simulation.params.paper(),
            alpha_max,
            DEFAULT_SIGMA,
            *rho_max,
        );
    }
    let parking = with_parking_law(&paper, FIG7_ALPHA_MAX);
    [paper, parking]
}

/// One row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    /// The start.
    pub start: Start,
    /// `paper` or `parking`.
    pub controller: &'static str,
    /// Whether ρ < 0.05 m from some time on.
    pub reached: bool,
    /// From when, s.
    pub below_5_cm_from_s: Option<f64>,
    /// ρ at the end, m (NaN when the run failed).
    pub rho_final: f64,
    /// max |α|, rad.
    pub max_abs_alpha: f64,
    /// max |τ|, N m.
    pub max_abs_torque: f64,
    /// Why the run failed (empty when it did not).
    pub failure: String,
}

/// Runs one start under both laws.
#[must_use]
pub fn run_start(start: &Start) -> [SweepRow; 2] {
    runs_of(start).map(|run| {
        let controller = controller_name(&run.controller);
        match run_observed(&run, false, |_| {}) {
            Ok(result) => {
                let m = &result.metrics;
                let approach = m.approach();
                let below = approach.and_then(|a| a.below_5_cm_from_s);
                SweepRow {
                    start: *start,
                    controller,
                    reached: below.is_some() && m.fault.is_none(),
                    below_5_cm_from_s: below,
                    rho_final: approach.map_or(f64::NAN, |a| a.rho_final),
                    max_abs_alpha: m.max_abs_alpha_rad,
                    max_abs_torque: m.max_abs_torque_nm,
                    failure: csv_safe(m.fault.as_deref().unwrap_or("")),
                }
            }
            Err(error) => SweepRow {
                start: *start,
                controller,
                reached: false,
                below_5_cm_from_s: None,
                rho_final: f64::NAN,
                max_abs_alpha: f64::NAN,
                max_abs_torque: f64::NAN,
                failure: csv_safe(&error.to_string()),
            },
        }
    })
}

/// Runs every start on `threads` threads; rows in start order, paper first.
pub fn run_sweep(starts: &[Start], threads: usize) -> Result<Vec<SweepRow>, OutputError> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| OutputError {
            message: format!("cannot start {threads} threads: {e}"),
        })?;
    // Ctrl-C or SIGTERM (crate::signals) skips the starts not yet begun;
    // the sweep then writes nothing.
    let rows: Vec<Option<[SweepRow; 2]>> = pool.install(|| {
        starts
            .par_iter()
            .map(|start| (!crate::signals::interrupted()).then(|| run_start(start)))
            .collect()
    });
    let rows: Option<Vec<[SweepRow; 2]>> = rows.into_iter().collect();
    let rows = rows.ok_or_else(|| OutputError {
        message: "interrupted: nothing was written".to_string(),
    })?;
    Ok(rows.into_iter().flatten().collect())
}

/// Per controller: how many starts reached the goal, and the worst start.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepSummary {
    /// The controller.
    pub controller: &'static str,
    /// Starts run.
    pub starts: usize,
    /// Starts that reached ρ < 0.05 m within 60 s.
    pub reached: usize,
    /// reached / starts.
    pub fraction_reached: f64,
    /// Runs that fell, diverged or failed.
    pub failed: usize,
    /// The start with the largest final ρ (a failed run counts as worst).
    pub worst: Option<SweepRow>,
    /// The median time to stay below 5 cm over the starts that reached it, s.
    pub median_below_5_cm_from_s: Option<f64>,
    /// The largest max |α| over the runs that did not fail, rad.
    pub max_abs_alpha: f64,
    /// The largest max |τ| over the runs that did not fail, N m.
    pub max_abs_torque: f64,
}

/// The summaries of both controllers.
#[must_use]
pub fn summarize(rows: &[SweepRow]) -> Vec<SweepSummary> {
    [PAPER, PARKING]
        .into_iter()
        .map(|controller| {
            let mine: Vec<&SweepRow> = rows.iter().filter(|r| r.controller == controller).collect();
            let reached = mine.iter().filter(|r| r.reached).count();
            let failed: Vec<&&SweepRow> = mine.iter().filter(|r| !r.failure.is_empty()).collect();
            let worst = failed.first().map(|r| (**r).clone()).or_else(|| {
                mine.iter()
                    .max_by(|a, b| a.rho_final.total_cmp(&b.rho_final))
                    .map(|r| (*r).clone())
            });
            let median = spread(mine.iter().filter_map(|r| r.below_5_cm_from_s)).median;
            let ok = mine.iter().filter(|r| r.failure.is_empty());
            SweepSummary {
                controller,
                starts: mine.len(),
                reached,
                fraction_reached: if mine.is_empty() {
                    0.0
                } else {
                    reached as f64 / mine.len() as f64
                },
                failed: failed.len(),
                worst,
                median_below_5_cm_from_s: median,
                max_abs_alpha: ok.clone().map(|r| r.max_abs_alpha).fold(0.0, f64::max),
                max_abs_torque: ok.map(|r| r.max_abs_torque).fold(0.0, f64::max),
            }
        })
        .collect()
}

/// The header of `sweep.csv`: one row per start, the paper's law's columns
/// then the parking law's.
pub const CSV_HEADER: &str = "index,rho0_m,phi0_rad,theta0_rad,\
paper_reached,paper_below_5_cm_from_s,paper_rho_final_m,paper_max_abs_alpha_rad,paper_max_abs_torque_nm,paper_failure,\
parking_reached,parking_below_5_cm_from_s,parking_rho_final_m,parking_max_abs_alpha_rad,parking_max_abs_torque_nm,parking_failure";

fn csv(rows: &[SweepRow]) -> String {
    let mut by_start: std::collections::BTreeMap<usize, [Option<&SweepRow>; 2]> =
        std::collections::BTreeMap::new();
    for r in rows {
        let slot = usize::from(r.controller == PARKING);
        by_start.entry(r.start.index).or_default()[slot] = Some(r);
    }
    let mut text = String::from(CSV_HEADER);
    text.push('\n');
    for pair in by_start.values() {
        let Some(start) = pair.iter().flatten().next().map(|r| r.start) else {
            continue;
        };
        text.push_str(&format!(
            "{},{},{},{}",
            start.index, start.rho, start.phi, start.theta
        ));
        for row in pair {
            match row {
                Some(r) => text.push_str(&format!(
                    ",{},{},{},{},{},{}",
                    r.reached,
                    r.below_5_cm_from_s.map_or(String::new(), |t| t.to_string()),
                    csv_number(r.rho_final),
                    csv_number(r.max_abs_alpha),
                    csv_number(r.max_abs_torque),
                    r.failure
                )),
                None => text.push_str(",,,,,,"),
            }
        }
        text.push('\n');
    }
    text
}

#[derive(Serialize)]
struct SweepJson<'a> {
    seed: u64,
    starts: usize,
    horizon_s: f64,
    reach_distance_m: f64,
    rho0_range_m: (f64, f64),
    summaries: &'a [SweepSummary],
}

fn draw(path: &std::path::Path, rows: &[SweepRow]) -> Result<(), OutputError> {
    use plotters::prelude::*;
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root
        .titled(
            "Position sweep: final distance after 60 s against the start",
            ("sans-serif", 26),
        )
        .map_err(|e| fail(e.to_string()))?;
    let curves: Vec<Curve> = [PAPER, PARKING]
        .into_iter()
        .enumerate()
        .map(|(i, controller)| Curve {
            label: if controller == PAPER {
                "paper (Section VI)".to_string()
            } else {
                "parking law".to_string()
            },
            color: RUN_COLORS[i],
            width: 0,
            points: rows
                .iter()
                .filter(|r| r.controller == controller && r.rho_final.is_finite())
                .map(|r| (r.start.rho, r.rho_final.max(1e-12).log10()))
                .collect(),
        })
        .collect();
    panel(
        &root,
        "log₁₀ ρ(60 s) against ρ₀ (every polar angle and heading)",
        "ρ₀ (m)",
        "log₁₀ ρ(60 s) (m)",
        &curves,
    )?;
    root.present().map_err(|e| fail(e.to_string()))
}

/// Writes `sweep.csv`, `sweep.png` and `sweep.json` into `dir`, atomically.
pub fn write_sweep(
    dir: &std::path::Path,
    seed: u64,
    starts: usize,
    rows: &[SweepRow],
) -> Result<Vec<std::path::PathBuf>, OutputError> {
    let summaries = summarize(rows);
    let mut json = serde_json::to_string_pretty(&SweepJson {
        seed,
        starts,
        horizon_s: SWEEP_HORIZON,
        reach_distance_m: REACH_DISTANCE,
        rho0_range_m: RHO_RANGE,
        summaries: &summaries,
    })
    .map_err(|e| OutputError {
        message: e.to_string(),
    })?;
    json.push('\n');
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            "sweep.csv".to_string(),
            bytes_writer(csv(rows).into_bytes()),
        ),
        (
            "sweep.png".to_string(),
            Box::new(|path: &std::path::Path| draw(path, rows)),
        ),
        ("sweep.json".to_string(), bytes_writer(json.into_bytes())),
    ];
    write_files_atomically(dir, files)
}
