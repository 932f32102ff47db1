//! The figures: the bundled font, a panel of curves, a panel of success
//! rates, and a scenario's figure and estimation figure, each drawn from a
//! table of its panels.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;

use super::files::OutputError;
use wip_sim::controller::ControllerSpec;
use wip_sim::run::RunResult;
use wip_sim::scenario::Scenario;
use wip_sim::trace::Quantity;

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`),
/// bundled so that the figures need no system font libraries.
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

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
    panel_with(area, caption, x_label, y_label, curves, false, None)
}

/// A tick's label: four significant digits, and never "-0" (a tick at a
/// rounding error from zero is zero).
fn tick(value: f64, span: f64) -> String {
    let value = if value.abs() <= 1e-9 * span.abs() {
        0.0
    } else {
        value
    };
    let text = crate::output::significant(value, 4);
    if text == "-0" {
        "0".to_string()
    } else {
        text
    }
}

/// The corner of a panel whose quarter holds the fewest of `curves`' points,
/// for the legend: it covers as little of the data as the panel allows.
fn emptiest_corner(curves: &[Curve], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let in_corner = |(px, py): (f64, f64), right: bool, upper: bool| {
        let u = (px - x.0) / (x.1 - x.0);
        let v = (py - y.0) / (y.1 - y.0);
        (if right { u > 0.55 } else { u < 0.45 }) && (if upper { v > 0.6 } else { v < 0.4 })
    };
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (position, right, upper) in corners {
        let count = curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|p| in_corner(**p, right, upper))
            .count();
        if count < best.1 {
            best = (position, count);
        }
    }
    best.0
}

/// [`panel`]; with `equal_axes` one metre is as long on both axes (a path);
/// with `categories`, x is a category's index and the ticks name them.
pub fn panel_with(
    area: &Area<'_>,
    caption: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    equal_axes: bool,
    categories: Option<&[String]>,
) -> Result<(), OutputError> {
    let fail = |e: String| OutputError {
        message: format!("cannot draw the panel `{caption}`: {e}"),
    };
    let (mut x0, mut x1) = match categories {
        Some(names) => (-0.5, names.len() as f64 - 0.5),
        None => bounds(curves.iter().flat_map(|c| c.points.iter().map(|p| p.0))),
    };
    let (mut y0, mut y1) = bounds(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)));
    let (label_x, label_y) = (42u32, 70u32);
    if equal_axes {
        // The plotting area in pixels (the caption and the label areas
        // taken off), and each axis widened about its centre to one scale.
        let (width, height) = area.dim_in_pixel();
        let width = f64::from(width.saturating_sub(label_y + 24)).max(1.0);
        let height = f64::from(height.saturating_sub(label_x + 24 + 30)).max(1.0);
        let scale = ((x1 - x0) / width).max((y1 - y0) / height);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1) = (cx - 0.5 * scale * width, cx + 0.5 * scale * width);
        (y0, y1) = (cy - 0.5 * scale * height, cy + 0.5 * scale * height);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(label_x)
        .y_label_area_size(label_y)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| fail(e.to_string()))?;
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let x_tick = move |v: &f64| match categories {
        Some(names) if (v - v.round()).abs() < 1e-6 && v.round() >= 0.0 => {
            names.get(v.round() as usize).cloned().unwrap_or_default()
        }
        Some(_) => String::new(),
        None => tick(*v, x_span),
    };
    let y_tick = move |v: &f64| tick(*v, y_span);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17));
    if let Some(names) = categories {
        mesh.x_labels(names.len() + 1).disable_x_mesh();
    }
    mesh.draw().map_err(|e| fail(e.to_string()))?;
    for curve in curves {
        let color = curve.color;
        let series = if curve.width == 0 {
            chart
                .draw_series(curve.points.iter().map(|p| {
                    Circle::new(
                        *p,
                        if curve.points.len() <= 2 { 7 } else { 2 },
                        color.filled(),
                    )
                }))
                .map_err(|e| fail(e.to_string()))?
        } else {
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(curve.width),
                ))
                .map_err(|e| fail(e.to_string()))?
        };
        if curve.width == 0 {
            series
                .label(curve.label.clone())
                .legend(move |(x, y)| Circle::new((x + 11, y), 4, color.filled()));
        } else {
            series.label(curve.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3))
            });
        }
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(emptiest_corner(curves, (x0, x1), (y0, y1)))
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
pub(super) fn draw_estimation(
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
/// What one panel of a scenario's figure plots.
#[derive(Clone, Copy)]
enum Plot {
    /// The path of O in the plane, per run.
    Path,
    /// One quantity against time, per run.
    PerRun(Quantity),
    /// α against α_r, per run.
    Pitch,
    /// τ_r and τ_l, per run.
    Torques,
    /// The Lyapunov function, per run that has one.
    Lyapunov,
}

/// One panel: its title, axis labels and what it plots.
struct Panel {
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    plot: Plot,
}

const fn panel_of(
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    plot: Plot,
) -> Panel {
    Panel {
        title,
        x_label,
        y_label,
        plot,
    }
}

/// A figure's layout: its size in pixels, its grid and its panels in order.
struct Layout {
    size: (u32, u32),
    grid: (usize, usize),
    panels: &'static [Panel],
}

const PATH: Panel = panel_of("path of O", "x_o (m)", "y_o (m)", Plot::Path);
const PITCH: Panel = panel_of("pitch α and reference α_r", "t (s)", "degrees", Plot::Pitch);
const SPEED: Panel = panel_of(
    "heading speed v",
    "t (s)",
    "v (m/s)",
    Plot::PerRun(Quantity::Speed),
);
const HEADING: Panel = panel_of(
    "heading θ",
    "t (s)",
    "θ (degrees)",
    Plot::PerRun(Quantity::Heading),
);
const TORQUES: Panel = panel_of("motor torques", "t (s)", "N m", Plot::Torques);

/// The paper's Figs. 3 and 4: a velocity controller.
const VELOCITY_LAYOUT: Layout = Layout {
    size: (1500, 1050),
    grid: (2, 2),
    panels: &[SPEED, HEADING, PITCH, TORQUES],
};

/// The paper's Fig. 7: a position controller.
const POSITION_LAYOUT: Layout = Layout {
    size: (1800, 1050),
    grid: (2, 3),
    panels: &[
        PATH,
        HEADING,
        PITCH,
        SPEED,
        panel_of(
            "distance ρ to the origin",
            "t (s)",
            "ρ (m)",
            Plot::PerRun(Quantity::Distance),
        ),
        panel_of(
            "Lyapunov function V of (65)",
            "t (s)",
            "V (m²/s²)",
            Plot::Lyapunov,
        ),
    ],
};

/// The parking law beside the paper's: ρ on a logarithmic scale, so that an
/// exponential approach is a straight line.
const PARKING_LAYOUT: Layout = Layout {
    size: (1800, 1050),
    grid: (2, 3),
    panels: &[
        PATH,
        panel_of(
            "distance ρ to the origin",
            "t (s)",
            "log₁₀ ρ (m)",
            Plot::PerRun(Quantity::LogDistance),
        ),
        PITCH,
        SPEED,
        panel_of(
            "yaw rate θ̇",
            "t (s)",
            "θ̇ (degrees/s)",
            Plot::PerRun(Quantity::YawRate),
        ),
        TORQUES,
    ],
};

/// The start's marker on a path.
const BLACK_MARKER: RGBColor = RGBColor(20, 20, 20);
/// The goal's marker on a path.
const GOAL_MARKER: RGBColor = RGBColor(214, 39, 40);

/// The curves of one panel.
fn curves(results: &[RunResult], plot: Plot) -> Vec<Curve> {
    let color = |i: usize| RUN_COLORS[i % RUN_COLORS.len()];
    let curve = |label: String, color: RGBColor, width: u32, points: Vec<(f64, f64)>| Curve {
        label,
        color,
        width,
        points,
    };
    let runs = results.iter().enumerate();
    match plot {
        Plot::Path => {
            let mut list: Vec<Curve> = runs
                .map(|(i, r)| curve(r.run.label.clone(), color(i), 2, r.traces.path().to_vec()))
                .collect();
            // The start (every run's, one marker when they share it) and the
            // goal, the origin.
            let starts: Vec<(f64, f64)> = results
                .iter()
                .filter_map(|r| r.traces.path().first().copied())
                .fold(Vec::new(), |mut list, p| {
                    if !list.contains(&p) {
                        list.push(p);
                    }
                    list
                });
            list.push(curve("start".into(), BLACK_MARKER, 0, starts));
            list.push(curve(
                "goal (the origin)".into(),
                GOAL_MARKER,
                0,
                vec![(0.0, 0.0)],
            ));
            list
        }
        Plot::PerRun(quantity) => runs
            .map(|(i, r)| curve(r.run.label.clone(), color(i), 2, series(r, quantity)))
            .collect(),
        Plot::Lyapunov => runs
            .filter(|(_, r)| r.lyapunov.is_some())
            .map(|(i, r)| {
                curve(
                    r.run.label.clone(),
                    color(i),
                    2,
                    series(r, Quantity::Lyapunov),
                )
            })
            .collect(),
        Plot::Pitch => runs
            .flat_map(|(i, r)| {
                [
                    curve(
                        format!("{} α_r", r.run.label),
                        lighter(color(i)),
                        4,
                        series(r, Quantity::PitchReference),
                    ),
                    curve(
                        format!("{} α", r.run.label),
                        color(i),
                        2,
                        series(r, Quantity::Pitch),
                    ),
                ]
            })
            .collect(),
        Plot::Torques => runs
            .flat_map(|(i, r)| {
                [
                    curve(
                        format!("{} τ_r", r.run.label),
                        color(i),
                        2,
                        series(r, Quantity::TorqueRight),
                    ),
                    curve(
                        format!("{} τ_l", r.run.label),
                        lighter(color(i)),
                        2,
                        series(r, Quantity::TorqueLeft),
                    ),
                ]
            })
            .collect(),
    }
}

/// A scenario's figure, in the layout of its controllers.
pub(super) fn draw_figure(
    path: &Path,
    scenario: &Scenario,
    results: &[RunResult],
) -> Result<(), OutputError> {
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let runs = |f: fn(&ControllerSpec) -> bool| results.iter().any(|r| f(&r.run.controller));
    let layout = if runs(|c| matches!(c, ControllerSpec::Parking { .. })) {
        &PARKING_LAYOUT
    } else if runs(|c| matches!(c, ControllerSpec::Position { .. })) {
        &POSITION_LAYOUT
    } else {
        &VELOCITY_LAYOUT
    };
    let root = BitMapBackend::new(path, layout.size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root
        .titled(&scenario.title, ("sans-serif", 28))
        .map_err(|e| fail(e.to_string()))?;
    let areas = root.split_evenly(layout.grid);
    for (area, panel_spec) in areas.iter().zip(layout.panels) {
        panel_with(
            area,
            panel_spec.title,
            panel_spec.x_label,
            panel_spec.y_label,
            &curves(results, panel_spec.plot),
            matches!(panel_spec.plot, Plot::Path),
            None,
        )?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}
