//! The files a scenario writes: `DIR/<run>.csv` per run, `DIR/<scenario>.png`
//! with the panels of the paper's figure, and `DIR/summary.json`. All are
//! written to hidden temporary files first and renamed into place only when
//! every one of them is complete, `summary.json` last; on a failure the
//! temporary files are removed, so no partial file is left looking complete.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use wip_dynamics::state;

use plotters::prelude::*;
use serde::Serialize;

use wip_sim::controller::ControllerSpec;
use wip_sim::metrics::Metrics;
use wip_sim::run::RunResult;
use wip_sim::scenario::{Scenario, OUTPUT_BUDGET_BYTES};
use wip_sim::trace::Quantity;

/// The CSV header of every run.
pub const CSV_HEADER: &str = "t,x_o,y_o,theta,alpha,alpha_dot,v,theta_dot,tau_r,tau_l,alpha_r";

/// An output that could not be written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputError {
    /// What failed, naming the path.
    pub message: String,
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for OutputError {}

/// Creates `dir` if needed and checks that files can be created in it.
pub fn check_writable(dir: &Path) -> Result<(), OutputError> {
    let fail = |e: std::io::Error| OutputError {
        message: format!("cannot write to --out `{}`: {e}", dir.display()),
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(".wip-write-probe");
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)
}

/// A run's samples as CSV with [`CSV_HEADER`]; numbers in Rust's shortest
/// round-trip form.
#[must_use]
pub fn csv(result: &RunResult) -> String {
    let mut unlimited = u64::MAX;
    csv_within(result, &mut unlimited).unwrap_or_default()
}

/// [`csv`], counting its bytes against `budget` (what is left of the output
/// budget): the text stops growing, and the call fails, as soon as it would
/// pass the budget, whatever the length of its numbers.
pub fn csv_within(result: &RunResult, budget: &mut u64) -> Result<String, OutputError> {
    let over = |written: usize| {
        OutputError {
        message: format!(
            "the CSV of run `{}` passes the output budget after {written} bytes (the budget is {} MB of CSV in all): lower `output_rate` (or --output-rate HZ) or the horizon; nothing was written",
            result.run.name,
            OUTPUT_BUDGET_BYTES / 1_000_000
        ),
    }
    };
    let mut text = String::with_capacity(result.samples.len().min(1 << 20) * 160);
    text.push_str(CSV_HEADER);
    text.push('\n');
    for s in &result.samples {
        if text.len() as u64 > *budget {
            return Err(over(text.len()));
        }
        let x = &s.state;
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{}",
            s.time,
            x[state::X_O],
            x[state::Y_O],
            x[state::YAW],
            x[state::PITCH],
            x[state::PITCH_RATE],
            x[state::SPEED],
            x[state::YAW_RATE],
            s.torques[0],
            s.torques[1],
            s.pitch_reference
        );
    }
    let length = text.len() as u64;
    if length > *budget {
        return Err(over(text.len()));
    }
    *budget -= length;
    Ok(text)
}

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    title: &'a str,
    runs: Vec<&'a Metrics>,
}

/// `summary.json`: the scenario's name and each run's [`Metrics`].
#[must_use]
pub fn summary_json(scenario: &Scenario, results: &[RunResult]) -> String {
    let summary = Summary {
        scenario: &scenario.name,
        title: &scenario.title,
        runs: results.iter().map(|r| &r.metrics).collect(),
    };
    let mut text = serde_json::to_string_pretty(&summary)
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}

/// Writes one file at the path it is given (a hidden temporary).
pub type Writer<'a> = Box<dyn FnOnce(&Path) -> Result<(), OutputError> + 'a>;

/// The bytes of a file, as a [`Writer`].
#[must_use]
pub fn bytes_writer<'a>(bytes: Vec<u8>) -> Writer<'a> {
    Box::new(move |path: &Path| write_file(path, &bytes))
}

/// Writes `files` (name, writer) into `dir` atomically as a set: each to a
/// hidden temporary first, then all renamed into place in order, the last
/// one last. A file the set replaces is kept aside until the whole set is in
/// place, so that on any failure (a write, a rename, or an interruption by
/// Ctrl-C or SIGTERM, see [`crate::signals`]) the temporaries are removed,
/// the files already placed are taken back and the old ones restored: the
/// directory holds either the whole new set or what it held before. Returns
/// the paths written.
pub fn write_files_atomically(
    dir: &Path,
    files: Vec<(String, Writer<'_>)>,
) -> Result<Vec<PathBuf>, OutputError> {
    check_writable(dir)?;
    let interrupted = || OutputError {
        message: "interrupted: nothing was written".to_string(),
    };
    let mut pending: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (name, writer) in files {
        let (temporary, path) = paths(dir, &name);
        pending.push((temporary.clone(), path));
        if crate::signals::interrupted() {
            remove_all(&pending);
            return Err(interrupted());
        }
        if let Err(error) = writer(&temporary) {
            remove_all(&pending);
            return Err(error);
        }
    }
    if crate::signals::interrupted() {
        remove_all(&pending);
        return Err(interrupted());
    }
    // Set aside every file the set replaces.
    let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (_, path) in &pending {
        if path.is_dir() {
            restore(&aside, &[]);
            remove_all(&pending);
            return Err(OutputError {
                message: format!(
                    "cannot replace `{}`: it is a directory; nothing was written",
                    path.display()
                ),
            });
        }
        if path.exists() {
            let backup = backup_path(path);
            if let Err(e) = std::fs::rename(path, &backup) {
                restore(&aside, &[]);
                remove_all(&pending);
                return Err(OutputError {
                    message: format!("cannot set `{}` aside to replace it: {e}", path.display()),
                });
            }
            aside.push((backup, path.clone()));
        }
    }
    let mut written: Vec<PathBuf> = Vec::new();
    for (temporary, path) in &pending {
        if let Err(e) = std::fs::rename(temporary, path) {
            restore(&aside, &written);
            remove_all(&pending);
            return Err(OutputError {
                message: format!(
                    "cannot move `{}` into place: {e}; nothing was written (the files it would replace are as they were)",
                    path.display()
                ),
            });
        }
        written.push(path.clone());
    }
    for (backup, _) in &aside {
        let _ = std::fs::remove_file(backup);
    }
    Ok(written)
}

/// The name a replaced file is kept under until its set is in place.
fn backup_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.replaced"))
}

/// Takes back the files `placed` and puts the files set `aside` back.
fn restore(aside: &[(PathBuf, PathBuf)], placed: &[PathBuf]) {
    for path in placed {
        let _ = std::fs::remove_file(path);
    }
    for (backup, path) in aside {
        let _ = std::fs::rename(backup, path);
    }
}

/// Writes every output of a scenario into `dir` (the CSVs, the figure, then
/// `summary.json`); returns the paths written.
pub fn write_outputs(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
) -> Result<Vec<PathBuf>, OutputError> {
    write_outputs_within(dir, scenario, results, OUTPUT_BUDGET_BYTES)
}

/// [`write_outputs`] with a budget of `budget` bytes of CSV in all: it bounds
/// the bytes actually produced, across the runs, so that a set over it
/// writes nothing.
pub fn write_outputs_within(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
    budget: u64,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut files: Vec<(String, Writer<'_>)> = Vec::new();
    let mut budget = budget;
    for result in results {
        files.push((
            format!("{}.csv", result.run.name),
            bytes_writer(csv_within(result, &mut budget)?.into_bytes()),
        ));
    }
    files.push((
        format!("{}.png", scenario.name),
        Box::new(|path: &Path| draw_figure(path, scenario, results)),
    ));
    if results.iter().any(|r| r.metrics.estimation.is_some()) {
        files.push((
            format!("{}-estimation.png", scenario.name),
            Box::new(|path: &Path| draw_estimation(path, scenario, results)),
        ));
    }
    files.push((
        "summary.json".to_string(),
        bytes_writer(summary_json(scenario, results).into_bytes()),
    ));
    write_files_atomically(dir, files)
}

/// The hidden temporary and the final path of a file named `name` in `dir`.
fn paths(dir: &Path, name: &str) -> (PathBuf, PathBuf) {
    // The temporary keeps the extension: the bitmap backend picks its encoder by it.
    let (stem, extension) = name.rsplit_once('.').unwrap_or((name, "tmp"));
    (
        dir.join(format!(".{stem}.partial.{extension}")),
        dir.join(name),
    )
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    std::fs::write(path, bytes).map_err(|e| OutputError {
        message: format!("cannot write `{}`: {e}", path.display()),
    })
}

fn remove_all(pending: &[(PathBuf, PathBuf)]) {
    for (temporary, _) in pending {
        let _ = std::fs::remove_file(temporary);
    }
}

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`),
/// bundled so that the figures need no system font libraries.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the bundled font once per process.
pub fn register_font() -> Result<(), OutputError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(OutputError {
            message: "the bundled font could not be loaded".into(),
        })
    }
}

/// The colours of successive runs or controllers.
pub const RUN_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// A curve of a panel: a line, or markers where `width` is 0.
pub struct Curve {
    /// Its legend.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// The line width, px; 0 draws a small disc at each point instead.
    pub width: u32,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if !low.is_finite() || !high.is_finite() {
        return (-1.0, 1.0);
    }
    let span = high - low;
    let pad = if span > 1e-12 {
        0.05 * span
    } else {
        0.1 * high.abs().max(1e-3)
    };
    (low - pad, high + pad)
}

/// A panel of a figure.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Draws `curves` in `area` with a caption, axis labels and a legend.
pub fn panel(
    area: &Area<'_>,
    caption: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<(), OutputError> {
    let fail = |e: String| OutputError {
        message: format!("cannot draw the panel `{caption}`: {e}"),
    };
    let (x0, x1) = bounds(curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)));
    let (y0, y1) = bounds(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| fail(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    for curve in curves {
        let color = curve.color;
        let series = if curve.width == 0 {
            chart
                .draw_series(
                    curve
                        .points
                        .iter()
                        .map(|p| Circle::new(*p, 2, color.filled())),
                )
                .map_err(|e| fail(e.to_string()))?
        } else {
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(curve.width),
                ))
                .map_err(|e| fail(e.to_string()))?
        };
        series.label(curve.label.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3))
        });
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    Ok(())
}

/// Success rates of one group (a controller, or a controller and setup) for
/// [`rate_panel`]: per point its x, the rate and its interval's ends.
pub struct RateSeries {
    /// Its legend.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// (x, rate, low, high).
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// Success rates as markers with error bars on a fixed [0, 1] axis, each
/// group offset by its share of `spacing` so that equal rates stay visible.
/// With `categories`, x is the index of a category and the categories' names
/// are written under the axis.
pub fn rate_panel(
    area: &Area<'_>,
    caption: &str,
    x_label: &str,
    series: &[RateSeries],
    categories: Option<&[String]>,
    spacing: f64,
) -> Result<(), OutputError> {
    let fail = |e: String| OutputError {
        message: format!("cannot draw the panel `{caption}`: {e}"),
    };
    let (x0, x1) = match categories {
        Some(names) => (-0.5, names.len() as f64 - 0.5),
        None => {
            let (low, high) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
            (low - spacing, high + spacing)
        }
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(if categories.is_some() { 30 } else { 42 })
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, -0.02..1.02)
        .map_err(|e| fail(e.to_string()))?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc("success rate")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17));
    if categories.is_some() {
        mesh.x_labels(0).disable_x_mesh();
    }
    mesh.draw().map_err(|e| fail(e.to_string()))?;
    let groups = series.len().max(1) as f64;
    for (g, group) in series.iter().enumerate() {
        let color = group.color;
        let offset = spacing * ((g as f64 + 0.5) / groups - 0.5);
        chart
            .draw_series(group.points.iter().map(|&(x, rate, low, high)| {
                ErrorBar::new_vertical(x + offset, low, rate, high, color.stroke_width(2), 8)
            }))
            .map_err(|e| fail(e.to_string()))?;
        chart
            .draw_series(
                group
                    .points
                    .iter()
                    .map(|&(x, rate, _, _)| Circle::new((x + offset, rate), 5, color.filled())),
            )
            .map_err(|e| fail(e.to_string()))?
            .label(group.label.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    if let Some(names) = categories {
        let base = area.get_base_pixel();
        let style = TextStyle::from(("sans-serif", 15).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ),
        );
        for (i, name) in names.iter().enumerate() {
            let (x, y) = chart.backend_coord(&(i as f64, -0.02));
            area.draw(&Text::new(
                name.clone(),
                (x - base.0, y - base.1 + 6),
                style.clone(),
            ))
            .map_err(|e| fail(e.to_string()))?;
        }
    }
    Ok(())
}

fn series(result: &RunResult, quantity: Quantity) -> Vec<(f64, f64)> {
    result.traces.points(quantity)
}

/// A lighter shade of `color`.
#[must_use]
pub fn lighter(color: RGBColor) -> RGBColor {
    let mix = |c: u8| ((u16::from(c) + 2 * 230) / 3) as u8;
    RGBColor(mix(color.0), mix(color.1), mix(color.2))
}

/// Draws the estimator against the truth: the pitch and its estimate, the
/// pitch error, and the pitch gyro's bias with its estimate, per run.
fn draw_estimation(
    path: &Path,
    scenario: &Scenario,
    results: &[RunResult],
) -> Result<(), OutputError> {
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1500, 1200)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let estimator = results
        .iter()
        .find_map(|r| r.metrics.estimation.map(|e| e.estimator.name()))
        .unwrap_or("");
    let root = root
        .titled(
            &format!(
                "{}: the {estimator} estimator against the truth",
                scenario.title
            ),
            ("sans-serif", 26),
        )
        .map_err(|e| fail(e.to_string()))?;
    let color = |i: usize| RUN_COLORS[i % RUN_COLORS.len()];
    let (mut pitch, mut error, mut bias) = (Vec::new(), Vec::new(), Vec::new());
    for (i, r) in results.iter().enumerate() {
        let curve = |label: &str, shade: RGBColor, width: u32, quantity: Quantity| Curve {
            label: format!("{} {label}", r.run.label),
            color: shade,
            width,
            points: series(r, quantity),
        };
        pitch.push(curve("α", lighter(color(i)), 4, Quantity::Pitch));
        pitch.push(curve("estimated α", color(i), 2, Quantity::EstimatedPitch));
        error.push(curve(
            "estimated − true α",
            color(i),
            2,
            Quantity::PitchError,
        ));
        bias.push(curve("true bias", lighter(color(i)), 4, Quantity::GyroBias));
        bias.push(curve(
            "estimated bias",
            color(i),
            2,
            Quantity::GyroBiasEstimate,
        ));
    }
    let areas = root.split_evenly((3, 1));
    panel(
        &areas[0],
        "pitch α and its estimate",
        "t (s)",
        "degrees",
        &pitch,
    )?;
    panel(&areas[1], "pitch error", "t (s)", "degrees", &error)?;
    panel(&areas[2], "pitch gyro bias", "t (s)", "°/s", &bias)?;
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(())
}

/// Draws the scenario's figure from the runs' traces (every sample, at the
/// figure's resolution): for velocity runs v, θ, α with α_r, and the
/// torques (Figs. 3–4); for position runs the path of O, θ, α with α_r, v, ρ
/// and V of (65) (Fig. 7, whose second panel of the second row is ρ); with
/// the parking law the path, log₁₀ ρ, α with α_r, v, θ̇ and the torques.
fn draw_figure(path: &Path, scenario: &Scenario, results: &[RunResult]) -> Result<(), OutputError> {
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let parking = results
        .iter()
        .any(|r| matches!(r.run.controller, ControllerSpec::Parking { .. }));
    let position = parking
        || results
            .iter()
            .any(|r| matches!(r.run.controller, ControllerSpec::Position { .. }));
    let size = if position { (1800, 1050) } else { (1500, 1050) };
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root
        .titled(&scenario.title, ("sans-serif", 28))
        .map_err(|e| fail(e.to_string()))?;
    let color = |i: usize| RUN_COLORS[i % RUN_COLORS.len()];
    let per_run = |label: &str, value: Quantity| -> Vec<Curve> {
        results
            .iter()
            .enumerate()
            .map(|(i, r)| Curve {
                label: format!("{}{label}", r.run.label),
                color: color(i),
                width: 2,
                points: series(r, value),
            })
            .collect()
    };
    let mut pitch = Vec::new();
    for (i, r) in results.iter().enumerate() {
        pitch.push(Curve {
            label: format!("{} α_r", r.run.label),
            color: lighter(color(i)),
            width: 4,
            points: series(r, Quantity::PitchReference),
        });
        pitch.push(Curve {
            label: format!("{} α", r.run.label),
            color: color(i),
            width: 2,
            points: series(r, Quantity::Pitch),
        });
    }
    let path_curves = || -> Vec<Curve> {
        results
            .iter()
            .enumerate()
            .map(|(i, r)| Curve {
                label: r.run.label.clone(),
                color: color(i),
                width: 2,
                points: r.traces.path().to_vec(),
            })
            .collect()
    };
    let torques = || {
        let mut torques = Vec::new();
        for (i, r) in results.iter().enumerate() {
            torques.push(Curve {
                label: format!("{} τ_r", r.run.label),
                color: color(i),
                width: 2,
                points: series(r, Quantity::TorqueRight),
            });
            torques.push(Curve {
                label: format!("{} τ_l", r.run.label),
                color: lighter(color(i)),
                width: 2,
                points: series(r, Quantity::TorqueLeft),
            });
        }
        torques
    };
    if parking {
        // The parking law beside the paper's: ρ on a logarithmic scale, so
        // that an exponential approach is a straight line.
        let areas = root.split_evenly((2, 3));
        panel(&areas[0], "path of O", "x_o (m)", "y_o (m)", &path_curves())?;
        panel(
            &areas[1],
            "distance ρ to the origin",
            "t (s)",
            "log₁₀ ρ (m)",
            &per_run("", Quantity::LogDistance),
        )?;
        panel(
            &areas[2],
            "pitch α and reference α_r",
            "t (s)",
            "degrees",
            &pitch,
        )?;
        panel(
            &areas[3],
            "heading speed v",
            "t (s)",
            "v (m/s)",
            &per_run("", Quantity::Speed),
        )?;
        panel(
            &areas[4],
            "yaw rate θ̇",
            "t (s)",
            "θ̇ (rad/s)",
            &per_run("", Quantity::YawRate),
        )?;
        panel(&areas[5], "motor torques", "t (s)", "N m", &torques())?;
    } else if position {
        let areas = root.split_evenly((2, 3));
        panel(&areas[0], "path of O", "x_o (m)", "y_o (m)", &path_curves())?;
        panel(
            &areas[1],
            "heading θ",
            "t (s)",
            "θ (rad)",
            &per_run("", Quantity::Heading),
        )?;
        panel(
            &areas[2],
            "pitch α and reference α_r",
            "t (s)",
            "degrees",
            &pitch,
        )?;
        panel(
            &areas[3],
            "heading speed v",
            "t (s)",
            "v (m/s)",
            &per_run("", Quantity::Speed),
        )?;
        panel(
            &areas[4],
            "distance ρ to the origin",
            "t (s)",
            "ρ (m)",
            &per_run("", Quantity::Distance),
        )?;
        let lyapunov: Vec<Curve> = results
            .iter()
            .enumerate()
            .filter(|(_, r)| r.lyapunov.is_some())
            .map(|(i, r)| Curve {
                label: r.run.label.clone(),
                color: color(i),
                width: 2,
                points: series(r, Quantity::Lyapunov),
            })
            .collect();
        panel(
            &areas[5],
            "Lyapunov function V of (65)",
            "t (s)",
            "V (m²/s²)",
            &lyapunov,
        )?;
    } else {
        let areas = root.split_evenly((2, 2));
        panel(
            &areas[0],
            "heading speed v",
            "t (s)",
            "v (m/s)",
            &per_run("", Quantity::Speed),
        )?;
        panel(
            &areas[1],
            "heading θ",
            "t (s)",
            "θ (rad)",
            &per_run("", Quantity::Heading),
        )?;
        panel(
            &areas[2],
            "pitch α and reference α_r",
            "t (s)",
            "degrees",
            &pitch,
        )?;
        panel(&areas[3], "motor torques", "t (s)", "N m", &torques())?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}
