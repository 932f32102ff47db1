//! A study's files: the header every shard agrees on, the rows of
//! `robustness.csv`, the cells of `robustness.json`, and `robustness.png`.

use std::collections::BTreeMap;
use wip_sim::plant::Imperfections;

use serde::Serialize;
use wip_sim::scenario::Overlay;

use super::criteria::{criterion_for, main_metric_name};
use super::rows::{rows_csv, StudyError, CSV_FILE};
use super::study::{controller_name, Header, Study, TrialRow, METRICS};
use crate::output::OutputError;
use crate::statistics::{distinct, spread, wilson_interval, Spread};

impl Study {
    /// The study's header.
    #[must_use]
    pub fn header(&self) -> Header {
        let criteria: BTreeMap<String, String> = self
            .scenario
            .runs
            .iter()
            .map(|r| {
                (
                    format!("{} {}", controller_name(&r.controller), r.name),
                    criterion_for(r).describe(),
                )
            })
            .collect();
        let main = self
            .scenario
            .runs
            .first()
            .map_or("", |r| main_metric_name(&criterion_for(r)));
        Header {
            scenario: self.scenario.name.clone(),
            seed: self.seed,
            trials_per_cell: self.trials,
            levels: self.levels.clone(),
            controllers: distinct(
                self.scenario
                    .runs
                    .iter()
                    .map(|r| controller_name(&r.controller).to_string()),
            ),
            setups: distinct(self.scenario.runs.iter().map(|r| r.name.clone())),
            criteria,
            main_metric: main.to_string(),
            conditions: describe_conditions(self),
            configuration: {
                // The nominal runs with the study's overlay applied: what a
                // trial draws around.
                let mut scenario = self.scenario.clone();
                let _ = scenario.apply(&self.overlay);
                wip_sim::configuration::Configuration::of(&scenario)
            },
        }
    }
}

/// The overlay's conditions, the estimator and the sensors when one runs
/// ([`describe_sensing`]), and the controllers' precision when it is f32.
fn describe_conditions(study: &Study) -> String {
    let conditions = describe_sensing(study);
    match study.scenario.runs.first() {
        Some(run) if run.simulation.precision == wip_sim::precision::Precision::F32 => {
            format!("{conditions}; controllers in f32")
        }
        _ => conditions,
    }
}

/// The overlay's conditions and, when an estimator runs, the estimator and
/// the sensors.
fn describe_sensing(study: &Study) -> String {
    let overlay = describe_overlay(&study.effective_overlay(), &study.initial_spread);
    let Some(run) = study.scenario.runs.first() else {
        return overlay;
    };
    let simulation = &run.simulation;
    if simulation.estimator == wip_sim::sensors::EstimatorKind::Truth {
        return overlay;
    }
    let s = &simulation.sensors;
    let sensing = format!(
        "estimator {}; sensors: IMU at (x {} m, z {} m), rate {}, gyro noise {} rad/s/sqrt(Hz), bias {:?} rad/s, random walk {} rad/s/sqrt(s), full scale {} rad/s, accelerometer noise {} m/s^2/sqrt(Hz), bias {:?} m/s^2, full scale {} m/s^2, {} counts per revolution",
        simulation.estimator.name(),
        s.mount.x,
        s.mount.z,
        s.imu_rate.map_or("the controller's".to_string(), |r| format!("{r} Hz")),
        s.gyro_noise_density,
        s.gyro_bias,
        s.gyro_bias_random_walk,
        s.gyro_full_scale,
        s.accelerometer_noise_density,
        s.accelerometer_bias,
        s.accelerometer_full_scale,
        s.counts_per_revolution
    );
    if overlay == "none" {
        sensing
    } else {
        format!("{overlay}; {sensing}")
    }
}

fn describe_overlay(overlay: &Overlay, spread: &[f64; 7]) -> String {
    let mut parts = Vec::new();
    if let Some(safety) = overlay.safety {
        parts.push(format!(
            "safety: torque_limit {} N m, tilt_limit {} rad",
            safety.torque_limit, safety.tilt_limit
        ));
    }
    if let Some(i) = overlay.imperfections {
        parts.push(format!(
            "imperfections: motor_torque_limit {} N m, noise std {:?}, pitch_rate_bias {} rad/s, measurement_delay {} samples, computation_delay {} s, friction viscous {} coulomb {} (rate {}), plant_scale {:?}",
            i.motor_torque_limit,
            i.noise.std_dev,
            i.noise.pitch_rate_bias,
            i.measurement_delay_samples,
            i.computation_delay,
            i.friction.viscous,
            i.friction.coulomb,
            i.friction.coulomb_rate,
            i.plant_scale
        ));
        let builder = Imperfections {
            dead_zone: i.dead_zone,
            battery: i.battery,
            timing: i.timing,
            imu_rotation: i.imu_rotation,
            center_of_mass_offset: i.center_of_mass_offset,
            backlash: i.backlash,
            ..Imperfections::default()
        };
        if !builder.is_off() {
            parts.push(format!(
                "dead_zone {:?}, battery {:?}, loop_timing {:?}, imu_rotation {:?} rad, center_of_mass_offset {} m, backlash {:?}",
                i.dead_zone, i.battery, i.timing, i.imu_rotation, i.center_of_mass_offset, i.backlash
            ));
        }
    }
    if let Some(c) = overlay.compensation {
        parts.push(format!(
            "compensation: dead_zone {}, supply {}, balance_point {}, friction {}",
            c.dead_zone, c.supply, c.balance_point, c.friction
        ));
    }
    if spread.iter().any(|s| *s != 0.0) {
        parts.push(format!("initial_spread {spread:?}"));
    }
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join("; ")
    }
}

/// One cell of `robustness.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// The controller.
    pub controller: String,
    /// The setup.
    pub setup: String,
    /// δ, per cent.
    pub level: f64,
    /// Trials run.
    pub trials: usize,
    /// Trials that met the criterion.
    pub successes: usize,
    /// successes / trials.
    pub success_rate: f64,
    /// The Wilson 95 % interval of the success rate.
    pub ci95: [f64; 2],
    /// Failures by kind (the reason up to its colon).
    pub failures: BTreeMap<String, usize>,
    /// Median and worst of each metric over the trials.
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// The cells of a study's rows, in the study's order.
#[must_use]
pub fn cells(header: &Header, rows: &[TrialRow]) -> Vec<Cell> {
    let mut cells = Vec::new();
    for controller in &header.controllers {
        for setup in &header.setups {
            for level in &header.levels {
                let members: Vec<&TrialRow> = rows
                    .iter()
                    .filter(|r| {
                        &r.controller == controller && &r.setup == setup && r.level == *level
                    })
                    .collect();
                let successes = members.iter().filter(|r| r.success).count();
                let (low, high) = wilson_interval(successes, members.len());
                let mut failures = BTreeMap::new();
                for row in members.iter().filter(|r| !r.success) {
                    let kind = row
                        .reason
                        .split(':')
                        .next()
                        .unwrap_or("")
                        .trim()
                        .to_string();
                    *failures.entry(kind).or_insert(0) += 1;
                }
                let metrics = METRICS
                    .iter()
                    .enumerate()
                    .map(|(i, name)| (*name, spread(members.iter().map(|r| r.metrics[i]))))
                    .collect();
                cells.push(Cell {
                    controller: controller.clone(),
                    setup: setup.clone(),
                    level: *level,
                    trials: members.len(),
                    successes,
                    success_rate: if members.is_empty() {
                        0.0
                    } else {
                        successes as f64 / members.len() as f64
                    },
                    ci95: [low, high],
                    failures,
                    metrics,
                });
            }
        }
    }
    cells
}

#[derive(Serialize)]
struct Report<'a> {
    #[serde(flatten)]
    header: &'a Header,
    cells: Vec<Cell>,
}

/// `robustness.json`.
#[must_use]
pub fn report_json(header: &Header, rows: &[TrialRow]) -> String {
    let report = Report {
        header,
        cells: cells(header, rows),
    };
    let mut text =
        serde_json::to_string_pretty(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}

/// The file names of a study's outputs: the summary.
pub const JSON_FILE: &str = "robustness.json";
/// The figure.
pub const PNG_FILE: &str = "robustness.png";

/// Writes a whole study's files into `dir`, atomically: `robustness.csv`,
/// `robustness.png`, then `robustness.json`.
pub fn write_study(
    dir: &std::path::Path,
    header: &Header,
    rows: &[TrialRow],
) -> Result<Vec<std::path::PathBuf>, StudyError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            CSV_FILE.to_string(),
            bytes_writer(rows_csv(rows).into_bytes()),
        ),
        (
            PNG_FILE.to_string(),
            Box::new(|path: &std::path::Path| draw_study(path, header, rows)),
        ),
        (
            JSON_FILE.to_string(),
            bytes_writer(report_json(header, rows).into_bytes()),
        ),
    ];
    write_files_atomically(dir, files)
}

/// The study's figure: the success rate against δ per controller and setup,
/// with its Wilson interval, and the main metric of every trial.
fn draw_study(
    path: &std::path::Path,
    header: &Header,
    rows: &[TrialRow],
) -> Result<(), OutputError> {
    use plotters::prelude::*;

    use crate::output::{rate_panel, register_font, Curve, RateSeries, RUN_COLORS};
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1600, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let title = format!(
        "Robustness: {} ({} trials per cell, conditions: {})",
        header.scenario,
        header.trials_per_cell,
        if header.conditions == "none" {
            "ideal"
        } else {
            "imperfect"
        }
    );
    let root = root
        .titled(&title, ("sans-serif", 26))
        .map_err(|e| fail(e.to_string()))?;
    let areas = root.split_evenly((1, 2));
    let cells = cells(header, rows);
    let mut rates = Vec::new();
    let mut spread = Vec::new();
    let groups: Vec<(String, String)> = header
        .controllers
        .iter()
        .flat_map(|c| header.setups.iter().map(move |s| (c.clone(), s.clone())))
        .collect();
    let step = header
        .levels
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(10.0);
    // With one level the x axis names the controllers and set-ups instead
    // of spreading them around that δ.
    let single = header.levels.len() == 1;
    let names: Vec<String> = groups.iter().map(|(c, s)| format!("{c} {s}")).collect();
    let width = if single {
        0.0
    } else if step.is_finite() {
        step * 0.6
    } else {
        1.0
    };
    for (g, (controller, setup)) in groups.iter().enumerate() {
        let color = RUN_COLORS[g % RUN_COLORS.len()];
        let label = format!("{controller} {setup}");
        rates.push(RateSeries {
            label: label.clone(),
            color,
            points: cells
                .iter()
                .filter(|c| &c.controller == controller && &c.setup == setup)
                .map(|c| {
                    let x = if single { g as f64 } else { c.level };
                    (x, c.success_rate, c.ci95[0], c.ci95[1])
                })
                .collect(),
        });
        let offset = (g as f64 + 0.5) / groups.len() as f64 - 0.5;
        let points = rows
            .iter()
            .filter(|r| {
                &r.controller == controller && &r.setup == setup && r.metrics[0].is_finite()
            })
            .map(|r| {
                let jitter = (r.id.trial as f64 + 0.5) / header.trials_per_cell as f64 - 0.5;
                let x = if single {
                    g as f64 + 0.6 * jitter
                } else {
                    r.level + width * (offset + jitter / groups.len() as f64)
                };
                (x, r.metrics[0].max(1e-15).log10())
            })
            .collect();
        spread.push(Curve {
            label,
            color,
            width: 0,
            points,
        });
    }
    let (x_label, spread_label) = if single {
        (
            format!("controller and set-up, δ = {} %", header.levels[0]),
            format!(
                "controller and set-up, δ = {} %, trials spread",
                header.levels[0]
            ),
        )
    } else {
        (
            "uncertainty δ (%)".to_string(),
            "uncertainty δ (%), trials spread".to_string(),
        )
    };
    rate_panel(
        &areas[0],
        "success rate with its Wilson 95 % interval",
        &x_label,
        &rates,
        single.then_some(names.as_slice()),
        width,
    )?;
    // The claim's threshold on the main metric, a line across the panel
    // for each distinct one among the set-ups.
    let (x0, x1) = if single {
        (-0.5, names.len() as f64 - 0.5)
    } else {
        let low = header.levels.iter().copied().fold(f64::INFINITY, f64::min);
        let high = header
            .levels
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        (low - 0.5 * width, high + 0.5 * width)
    };
    let mut thresholds: Vec<(f64, Vec<String>)> = Vec::new();
    for run in &header.configuration.runs {
        let owner = format!("{} {}", run.controller, run.name);
        match thresholds
            .iter_mut()
            .find(|(t, _)| *t == run.claim_threshold)
        {
            Some((_, owners)) => owners.push(owner),
            None if run.claim_threshold > 0.0 => {
                thresholds.push((run.claim_threshold, vec![owner]))
            }
            None => {}
        }
    }
    for (threshold, owners) in thresholds {
        spread.push(Curve {
            label: format!(
                "claim's threshold {} ({})",
                crate::output::significant(threshold, 3),
                owners.join(", ")
            ),
            color: RGBColor(90, 90, 90),
            width: 2,
            points: vec![(x0, threshold.log10()), (x1, threshold.log10())],
        });
    }
    crate::output::panel_with(
        &areas[1],
        &format!("log10 of the main metric: {}", header.main_metric),
        &spread_label,
        "log10",
        &spread,
        false,
        single.then_some(names.as_slice()),
    )?;
    root.present().map_err(|e| fail(e.to_string()))
}
