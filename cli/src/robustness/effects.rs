//! `wip robustness <scenario> --effects`: the figure under each imperfection
//! alone, then all together, for every controller that applies.
//!
//! Every effect is one of the realistic robot's imperfections
//! (`cli/scenarios/realistic.toml`, embedded), taken alone: the torque limit
//! at 80, 40 and 20 N m (the motors' limit and the safety layer's saturation,
//! which the LQR's design knows), the measurement noise without the gyro
//! bias, the gyro bias alone, a measurement delay of 1 and 2 samples, a
//! parameter mismatch of ±5, ±10 and ±20 % (the study's level δ: every
//! parameter but g drawn per trial), the axle friction, and the realistic set
//! itself; "ideal" first, for reference. No effect but the realistic set has
//! the tilt trip. Then the builder's imperfections ([`builder_effects`],
//! `cli/scenarios/builder-realistic.toml` at Table I's scale): the driver's
//! dead zone, the battery (a voltage drive), the loop's timing, the IMU
//! pitched 2° and the balance point c_z tan 2° off, each alone and with the
//! firmware's compensation of it, and all of them with the realistic set,
//! without and with every compensation. Every effect's study runs with the
//! same seed, so that the trials of one cell and the next share their draws.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;
use wip_control::safety::SafetyLimits;
use wip_sim::plant::{Friction, Imperfections, Noise};
use wip_sim::scenario::{overlay_from_toml, Overlay};

use super::report::{cells, Cell};
use super::rows::{csv_number, study_error, StudyError};
use super::shards::Shard;
use super::study::Header;
use super::{Progress, Study, TrialRow};
use crate::output::OutputError;

/// The realistic robot's overlay, whose imperfections the effects take one
/// at a time.
pub const REALISTIC_TOML: &str = include_str!("../../scenarios/realistic.toml");

/// The file names of an effects study.
pub const EFFECTS_CSV_FILE: &str = "effects.csv";
/// The summary.
pub const EFFECTS_JSON_FILE: &str = "effects.json";
/// The figure.
pub const EFFECTS_PNG_FILE: &str = "effects.png";

/// One condition of an effects study.
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    /// Its short name, a column of the table.
    pub name: String,
    /// What it sets, in words.
    pub description: String,
    /// The safety layer and imperfections of its trials.
    pub overlay: Overlay,
    /// Its uncertainty level δ, per cent.
    pub level: f64,
}

/// The torque the realistic overlay's limits are set against: Table I's
/// robot, whose first torque effect is 80 N m.
pub const TABLE_I_TORQUE: f64 = 80.0;

/// The torque scale of the robot of `study`'s first run, against Table I's
/// [`TABLE_I_TORQUE`]: for a voltage drive its motors' stall torque at the
/// wheel, N k_t V_s/R_m, over 80 N m; for a torque drive its weight times
/// its wheels' radius, (m_b + 2 m_w) g R, over Table I's (110.4 N m), which
/// is 1 for Table I at any c_z.
#[must_use]
pub fn torque_scale(study: &Study) -> f64 {
    let Some(run) = study.scenario.runs.first() else {
        return 1.0;
    };
    let p = &run.simulation.params;
    match run.simulation.drive {
        wip_sim::plant::Drive::Voltage(motor) => motor.stall_torque(p.gear_ratio) / TABLE_I_TORQUE,
        wip_sim::plant::Drive::Torque => {
            let table_i = wip_dynamics::general::Params::table_i();
            let weight_radius =
                |q: &wip_dynamics::general::Params| (q.m_b + 2.0 * q.m_w) * q.g * q.r;
            weight_radius(p) / weight_radius(&table_i)
        }
    }
}

/// A torque as an effect's name shows it.
fn torque_name(torque: f64) -> String {
    format!("{} N m", crate::output::significant(torque, 3))
}

/// An effect of one set of imperfections alone: no safety layer, no
/// compensation, no spread of the initial state, at level 0.
fn alone(name: &str, description: String, imperfections: Imperfections) -> Effect {
    Effect {
        name: name.to_string(),
        description,
        overlay: Overlay {
            safety: None,
            imperfections: Some(imperfections),
            compensation: None,
            initial_spread: [0.0; 7],
        },
        level: 0.0,
    }
}

/// The effects, in the table's order, from the realistic overlay, for
/// Table I's robot (`effects_scaled(1.0)`).
pub fn effects() -> Result<Vec<Effect>, StudyError> {
    effects_scaled(1.0)
}

/// The effects of a robot whose torques are `scale` times Table I's (see
/// [`torque_scale`]): its torque limits at 80, 40 and 20 N m times `scale`
/// (all of its stall torque, a half and a quarter, on a voltage drive) and
/// the realistic set's friction and limits scaled alike, each effect named
/// and described by the values it sets.
pub fn effects_scaled(scale: f64) -> Result<Vec<Effect>, StudyError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(study_error(format!(
            "the robot's torque scale is {scale:?}: accepted values are finite and > 0"
        )));
    }
    let realistic = overlay_from_toml(REALISTIC_TOML, "cli/scenarios/realistic.toml")
        .map_err(|e| study_error(e.to_string()))?;
    let (Some(mut safety), Some(mut all)) = (realistic.safety, realistic.imperfections) else {
        return Err(study_error(
            "the embedded realistic overlay lacks [safety] or [imperfections]",
        ));
    };
    safety.torque_limit *= scale;
    all.motor_torque_limit *= scale;
    all.friction.viscous *= scale;
    all.friction.coulomb *= scale;
    let realistic = Overlay {
        safety: Some(safety),
        imperfections: Some(all),
        ..realistic
    };
    let mut list = vec![Effect {
        name: "ideal".into(),
        description: "no imperfection".into(),
        overlay: Overlay::default(),
        level: 0.0,
    }];
    for limit in [80.0, 40.0, 20.0] {
        // Exact at scale 1 (Table I): x · 1 = x.
        let limit = limit * scale;
        list.push(Effect {
            name: torque_name(limit),
            description: format!(
                "the motors' torque limit and the safety layer's saturation at {} per wheel",
                torque_name(limit)
            ),
            overlay: Overlay {
                safety: Some(SafetyLimits {
                    torque_limit: limit,
                    tilt_limit: core::f64::consts::FRAC_PI_2,
                }),
                imperfections: Some(Imperfections {
                    motor_torque_limit: limit,
                    ..Imperfections::default()
                }),
                compensation: None,
                initial_spread: [0.0; 7],
            },
            level: 0.0,
        });
    }
    list.push(alone(
        "noise",
        format!(
            "measurement noise, standard deviations {:?} (x_o, y_o, θ, α, α̇, v, θ̇)",
            all.noise.std_dev
        ),
        Imperfections {
            noise: Noise {
                pitch_rate_bias: 0.0,
                ..all.noise
            },
            ..Imperfections::default()
        },
    ));
    list.push(alone(
        "gyro bias",
        format!("a pitch-rate bias of {} rad/s", all.noise.pitch_rate_bias),
        Imperfections {
            noise: Noise {
                std_dev: [0.0; 7],
                ..all.noise
            },
            ..Imperfections::default()
        },
    ));
    for samples in [1, 2] {
        list.push(alone(
            &format!("delay {samples}"),
            format!("a measurement delay of {samples} sample(s)"),
            Imperfections {
                measurement_delay_samples: samples,
                ..Imperfections::default()
            },
        ));
    }
    for level in [5.0, 10.0, 20.0] {
        list.push(Effect {
            name: format!("±{level} %"),
            description: format!(
                "every parameter but g drawn per trial within ±{level} % of nominal"
            ),
            overlay: Overlay::default(),
            level,
        });
    }
    let Friction {
        viscous,
        coulomb,
        coulomb_rate,
    } = all.friction;
    list.push(alone(
        "friction",
        format!(
            "axle friction: viscous {} N m s/rad, Coulomb {} N m (rate {coulomb_rate} rad/s)",
            crate::output::significant(viscous, 6),
            crate::output::significant(coulomb, 6)
        ),
        Imperfections {
            friction: all.friction,
            ..Imperfections::default()
        },
    ));
    list.push(Effect {
        name: "realistic".into(),
        description: format!(
            "all of cli/scenarios/realistic.toml: {} N m, tilt trip at {} rad, noise, gyro bias, delay {}, friction, masses and inertias 5 % off",
            all.motor_torque_limit, safety.tilt_limit, all.measurement_delay_samples
        ),
        overlay: realistic,
        level: 0.0,
    });
    Ok(list)
}

/// The builder's imperfections of a robot of `drive` whose torques are
/// `scale` times Table I's (see [`torque_scale`]), its design's c_z being
/// `c_z`, each alone and all together with the realistic set, without and
/// with the firmware's compensations:
/// - the driver's dead zone: 20 % of the duty for a voltage drive (hobby
///   H-bridges and gearmotors: 5–40 %), 5 % of the motors' limit for a
///   torque drive (a hub motor's cogging and current-loop offset);
/// - the battery (a voltage drive): a pack of 7/6 of the motors' supply when
///   full and 11/12 at its cut-off (8.4 and 6.6 V for a 7.2 V supply, a 2S
///   lithium pack's), 0.25 Ω, a quarter charged: the last quarter of a
///   discharge, 19 % below full;
/// - the loop's timing: each sample up to a quarter period late, 1 % of the
///   commands lost;
/// - the IMU pitched 2° on the body;
/// - the balance point: c_x = c_z tan 2°, which the design takes as 0;
/// - the gears' backlash (a geared robot with its rotors' inertia, `geared`):
///   2° of play at the wheel, the teeth's contact at 50 Hz, damping ratio
///   0.1 (a small plastic gear train's; a direct drive has no gear).
pub fn builder_effects(
    drive: &wip_sim::plant::Drive,
    scale: f64,
    sample_period: f64,
    c_z: f64,
    geared: bool,
) -> Result<Vec<Effect>, StudyError> {
    use wip_sim::plant::{Backlash, Battery, Compensation, DeadZoneSetting, LoopTiming};
    let realistic = effects_scaled(scale)?
        .into_iter()
        .find(|e| e.name == "realistic")
        .ok_or_else(|| study_error("the realistic effect is missing"))?
        .overlay;
    let Some(all) = realistic.imperfections else {
        return Err(study_error("the realistic overlay lacks [imperfections]"));
    };
    let voltage = matches!(drive, wip_sim::plant::Drive::Voltage(_));
    let tilt = 2f64.to_radians();
    let (dead_zone, dead_zone_name) = if voltage {
        (DeadZoneSetting::Fraction(0.2), "20 % of the duty")
    } else {
        (DeadZoneSetting::Fraction(0.05), "5 % of the motors' limit")
    };
    let battery = match drive {
        wip_sim::plant::Drive::Voltage(motor) => Some(Battery {
            full_voltage: motor.supply_voltage * 7.0 / 6.0,
            empty_voltage: motor.supply_voltage * 11.0 / 12.0,
            capacity: 1.0,
            internal_resistance: 0.25,
            initial_charge: 0.25,
        }),
        wip_sim::plant::Drive::Torque => None,
    };
    let timing = LoopTiming {
        jitter: 0.25 * sample_period,
        overrun_rate: 0.01,
    };
    let offset = c_z * tilt.tan();
    let mut list = vec![alone(
        "dead zone",
        format!("the driver's dead zone: {dead_zone_name}"),
        Imperfections {
            dead_zone,
            // A torque drive's dead zone is a fraction of its limit.
            motor_torque_limit: if voltage {
                f64::INFINITY
            } else {
                all.motor_torque_limit
            },
            ..Imperfections::default()
        },
    )];
    if let Some(battery) = battery {
        list.push(alone(
            "battery",
            format!(
                "a battery of {} V full, {} V empty, {} Ω, {} % charged",
                crate::output::significant(battery.full_voltage, 3),
                crate::output::significant(battery.empty_voltage, 3),
                battery.internal_resistance,
                battery.initial_charge * 100.0
            ),
            Imperfections {
                battery: Some(battery),
                ..Imperfections::default()
            },
        ));
    }
    list.push(alone(
        "loop timing",
        format!(
            "each sample up to {} s late, {} % of the commands lost",
            crate::output::significant(timing.jitter, 3),
            timing.overrun_rate * 100.0
        ),
        Imperfections {
            timing,
            ..Imperfections::default()
        },
    ));
    list.push(alone(
        "IMU tilt",
        "the IMU pitched 2° on the body".to_string(),
        Imperfections {
            imu_rotation: [0.0, tilt, 0.0],
            ..Imperfections::default()
        },
    ));
    list.push(alone(
        "balance point",
        format!(
            "the centre of mass {} m forward of the design's (c_z tan 2°)",
            crate::output::significant(offset, 3)
        ),
        Imperfections {
            center_of_mass_offset: offset,
            ..Imperfections::default()
        },
    ));
    let backlash = geared.then_some(Backlash {
        play: 2f64.to_radians(),
        contact_frequency: wip_sim::backlash::DEFAULT_CONTACT_FREQUENCY,
        damping_ratio: wip_sim::backlash::DEFAULT_DAMPING_RATIO,
    });
    if let Some(backlash) = backlash {
        list.push(alone(
            "backlash",
            "2° of play in each wheel's gear, the teeth's contact at 50 Hz".to_string(),
            Imperfections {
                backlash: Some(backlash),
                ..Imperfections::default()
            },
        ));
    }
    // Each compensation against the imperfection it answers.
    let answered =
        |name: &str, description: &str, of: &Effect, compensation: Compensation| Effect {
            name: name.to_string(),
            description: format!("{}, with {description}", of.description),
            overlay: Overlay {
                compensation: Some(compensation),
                ..of.overlay
            },
            level: 0.0,
        };
    let alone_effects = list.clone();
    for of in &alone_effects {
        let (name, description, compensation) = match of.name.as_str() {
            "dead zone" => (
                "dead zone + inverse",
                "the firmware's dead-zone inverse",
                Compensation {
                    dead_zone: true,
                    ..Compensation::default()
                },
            ),
            "battery" => (
                "battery + supply",
                "the duties against the measured supply",
                Compensation {
                    supply: true,
                    ..Compensation::default()
                },
            ),
            "IMU tilt" | "balance point" => (
                if of.name == "IMU tilt" {
                    "IMU tilt + estimate"
                } else {
                    "balance point + estimate"
                },
                "the balance-point estimate",
                Compensation {
                    balance_point: true,
                    ..Compensation::default()
                },
            ),
            _ => continue,
        };
        list.push(answered(name, description, of, compensation));
    }
    let builder = Imperfections {
        dead_zone,
        battery,
        timing,
        imu_rotation: [0.0, tilt, 0.0],
        center_of_mass_offset: offset,
        backlash,
        ..all
    };
    list.push(Effect {
        name: "builder".into(),
        description: "the realistic set and every imperfection above together".into(),
        overlay: Overlay {
            imperfections: Some(builder),
            compensation: None,
            ..realistic
        },
        level: 0.0,
    });
    list.push(Effect {
        name: "compensated".into(),
        description:
            "the builder set with the firmware's dead-zone inverse, supply compensation, balance-point estimate and friction feed-forward".into(),
        overlay: Overlay {
            imperfections: Some(builder),
            compensation: Some(Compensation {
                dead_zone: true,
                supply: true,
                balance_point: true,
                friction: true,
            }),
            ..realistic
        },
        level: 0.0,
    });
    Ok(list)
}

/// The study of one effect: `base`'s scenario, trials and seed under the
/// effect's overlay at its level.
#[must_use]
pub fn effect_study(base: &Study, effect: &Effect) -> Study {
    Study {
        scenario: base.scenario.clone(),
        trials: base.trials,
        seed: base.seed,
        levels: vec![effect.level],
        overlay: effect.overlay,
        initial_spread: base.initial_spread,
    }
}

/// One cell of the table: an effect's cell of a setup and controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EffectCell {
    /// The effect's name.
    pub effect: String,
    /// The study's cell (its `level` the effect's δ).
    #[serde(flatten)]
    pub cell: Cell,
}

/// Runs every effect's study in turn on `threads` threads; `None` when
/// `progress.stop` asked to stop. Every study is checked before any runs.
pub fn run_effects(
    base: &Study,
    list: &[Effect],
    threads: usize,
    progress: Progress<'_>,
) -> Result<Option<(Header, Vec<EffectCell>)>, StudyError> {
    let studies: Vec<Study> = list.iter().map(|e| effect_study(base, e)).collect();
    for (study, effect) in studies.iter().zip(list) {
        let mut check = study.scenario.clone();
        check
            .apply(&study.overlay)
            .map_err(|e| study_error(format!("effect `{}`: {e}", effect.name)))?;
        study.validate(Shard::ALL)?;
    }
    let mut table = Vec::new();
    for (study, effect) in studies.iter().zip(list) {
        let Some(rows) = study.run(Shard::ALL, threads, progress)? else {
            return Ok(None);
        };
        table.extend(effect_cells(study, effect, &rows));
    }
    let mut header = base.header();
    header.levels = list.iter().map(|e| e.level).collect();
    header.conditions = "one effect at a time: see `effects`".into();
    Ok(Some((header, table)))
}

fn effect_cells(study: &Study, effect: &Effect, rows: &[TrialRow]) -> Vec<EffectCell> {
    cells(&study.header(), rows)
        .into_iter()
        .map(|cell| EffectCell {
            effect: effect.name.clone(),
            cell,
        })
        .collect()
}

/// The total number of trials of an effects study.
#[must_use]
pub fn total_trials(base: &Study, list: &[Effect]) -> usize {
    list.iter()
        .map(|e| effect_study(base, e).total_trials())
        .sum()
}

fn metric(cell: &Cell, name: &str) -> (f64, f64) {
    cell.metrics.get(name).map_or((f64::NAN, f64::NAN), |s| {
        (s.median.unwrap_or(f64::NAN), s.worst.unwrap_or(f64::NAN))
    })
}

/// The header line of `effects.csv`.
pub const EFFECTS_CSV_HEADER: &str = "setup,controller,effect,level,trials,successes,success_rate,ci95_low,ci95_high,main_metric_median,main_metric_worst,max_abs_torque_worst_nm,control_effort_median,failures";

/// `effects.csv`: one row per cell, in the order of setups, controllers and
/// effects.
#[must_use]
pub fn effects_csv(header: &Header, table: &[EffectCell], list: &[Effect]) -> String {
    let mut text = format!("{EFFECTS_CSV_HEADER}\n");
    for row in ordered(header, table, list) {
        let c = &row.cell;
        let (main_median, main_worst) = metric(c, "main_metric");
        let (_, torque_worst) = metric(c, "max_abs_torque_nm");
        let (effort_median, _) = metric(c, "control_effort");
        let failures: Vec<String> = c
            .failures
            .iter()
            .map(|(kind, count)| format!("{kind} {count}"))
            .collect();
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            c.setup,
            c.controller,
            row.effect,
            c.level,
            c.trials,
            c.successes,
            c.success_rate,
            c.ci95[0],
            c.ci95[1],
            csv_number(main_median),
            csv_number(main_worst),
            csv_number(torque_worst),
            csv_number(effort_median),
            failures.join("; ")
        ));
    }
    text
}

fn ordered<'a>(header: &Header, table: &'a [EffectCell], list: &[Effect]) -> Vec<&'a EffectCell> {
    let mut rows = Vec::new();
    for setup in &header.setups {
        for controller in &header.controllers {
            for effect in list {
                rows.extend(table.iter().filter(|c| {
                    &c.cell.setup == setup
                        && &c.cell.controller == controller
                        && c.effect == effect.name
                }));
            }
        }
    }
    rows
}

#[derive(Serialize)]
struct EffectDescription<'a> {
    name: &'a str,
    description: &'a str,
    level: f64,
}

#[derive(Serialize)]
struct EffectsReport<'a> {
    #[serde(flatten)]
    header: &'a Header,
    effects: Vec<EffectDescription<'a>>,
    cells: Vec<&'a EffectCell>,
}

/// `effects.json`: the header, what each effect sets, and the cells.
#[must_use]
pub fn effects_json(header: &Header, table: &[EffectCell], list: &[Effect]) -> String {
    let report = EffectsReport {
        header,
        effects: list
            .iter()
            .map(|e| EffectDescription {
                name: &e.name,
                description: &e.description,
                level: e.level,
            })
            .collect(),
        cells: ordered(header, table, list),
    };
    let mut text =
        serde_json::to_string_pretty(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}

/// Writes `effects.csv`, `effects.png` and `effects.json` into `dir`,
/// atomically.
pub fn write_effects(
    dir: &Path,
    header: &Header,
    table: &[EffectCell],
    list: &[Effect],
) -> Result<Vec<PathBuf>, StudyError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            EFFECTS_CSV_FILE.to_string(),
            bytes_writer(effects_csv(header, table, list).into_bytes()),
        ),
        (
            EFFECTS_PNG_FILE.to_string(),
            Box::new(|path: &Path| draw_effects(path, header, table, list)),
        ),
        (
            EFFECTS_JSON_FILE.to_string(),
            bytes_writer(effects_json(header, table, list).into_bytes()),
        ),
    ];
    write_files_atomically(dir, files).map_err(|e| study_error(e.message))
}

/// One panel per setup: each effect's success rate per controller, markers
/// with their Wilson intervals on a fixed [0, 1] axis.
fn draw_effects(
    path: &Path,
    header: &Header,
    table: &[EffectCell],
    list: &[Effect],
) -> Result<(), OutputError> {
    use plotters::prelude::*;

    use crate::output::{rate_panel, register_font, RateSeries, RUN_COLORS};
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let height = 60 + 380 * header.setups.len().max(1) as u32;
    // Wide enough that the effects' names ("balance point + estimate") do
    // not overlap: about 180 pixels each.
    let width = (180 * list.len() as u32 + 160).max(1800);
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let title = format!(
        "One effect at a time: {} ({} trials per cell, success rate with its Wilson 95 % interval)",
        header.scenario, header.trials_per_cell
    );
    let root = root
        .titled(&title, ("sans-serif", 26))
        .map_err(|e| fail(e.to_string()))?;
    let areas = root.split_evenly((header.setups.len().max(1), 1));
    let names: Vec<String> = list.iter().map(|e| e.name.clone()).collect();
    let index: BTreeMap<&str, usize> = list
        .iter()
        .enumerate()
        .map(|(i, e)| (e.name.as_str(), i))
        .collect();
    for (area, setup) in areas.iter().zip(&header.setups) {
        let series: Vec<RateSeries> = header
            .controllers
            .iter()
            .enumerate()
            .map(|(g, controller)| RateSeries {
                label: controller.clone(),
                color: RUN_COLORS[g % RUN_COLORS.len()],
                points: table
                    .iter()
                    .filter(|c| &c.cell.setup == setup && &c.cell.controller == controller)
                    .filter_map(|c| {
                        let x = *index.get(c.effect.as_str())? as f64;
                        Some((x, c.cell.success_rate, c.cell.ci95[0], c.cell.ci95[1]))
                    })
                    .collect(),
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        rate_panel(area, setup, "", &series, Some(&names), 0.5)?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The builder's set of the effects, at Table I's scale, is the
    /// overlay file `cli/scenarios/builder-realistic.toml` (to its rounding
    /// of 2° and c_z tan 2°).
    #[test]
    fn the_builder_effect_at_table_i_is_the_builder_realistic_overlay() {
        let file = overlay_from_toml(
            include_str!("../../scenarios/builder-realistic.toml"),
            "cli/scenarios/builder-realistic.toml",
        )
        .unwrap();
        let list =
            builder_effects(&wip_sim::plant::Drive::Torque, 1.0, 0.001, 0.25, false).unwrap();
        let builder = list.iter().find(|e| e.name == "builder").unwrap();
        let (from_code, from_file) = (
            builder.overlay.imperfections.unwrap(),
            file.imperfections.unwrap(),
        );
        assert!((from_code.imu_rotation[1] - from_file.imu_rotation[1]).abs() < 1e-5);
        assert!((from_code.center_of_mass_offset - from_file.center_of_mass_offset).abs() < 1e-6);
        let rounded = Imperfections {
            imu_rotation: from_file.imu_rotation,
            center_of_mass_offset: from_file.center_of_mass_offset,
            ..from_code
        };
        assert_eq!(rounded, from_file);
        assert_eq!(builder.overlay.safety, file.safety);
        // Its compensated twin differs only by the compensations.
        let compensated = list.iter().find(|e| e.name == "compensated").unwrap();
        assert_eq!(
            compensated.overlay.imperfections,
            builder.overlay.imperfections
        );
        assert_eq!(
            compensated.overlay.compensation,
            Some(wip_sim::plant::Compensation {
                dead_zone: true,
                supply: true,
                balance_point: true,
                friction: true,
            })
        );
    }
}
