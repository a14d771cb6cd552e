//! SVG figures of a run, drawn from its trace rows in memory (no re-run): the path against the
//! reference in three projections (`path.svg`), the position error d, d̄ and ‖d‖ (`error.svg`),
//! the tilt α and twist δ (`attitude.svg`), the rotor forces with their limits and the thrust
//! (`rotors.svg`), and the free-fall and singularity margins (`margins.svg`); and the overlay of
//! `aerobat compare` (`compare.svg`). Every panel has a title, axis labels with units and a
//! legend. Only plotters' SVG backend is used, drawing into memory; each file is then written
//! atomically (a full disk or an interruption leaves no half-written figure).

use std::path::Path;

use aerobat_sim::TraceRow;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::{OutputError, write_atomic};

/// Pixel size of one panel.
const PANEL: (u32, u32) = (900, 300);

/// What a figure needs besides the rows.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotInfo {
    /// Scenario name.
    pub scenario: String,
    /// Controller name.
    pub controller: String,
    /// Rotor force limits (N), drawn when finite.
    pub rotor_limits: (f64, f64),
    /// What the singularity margin measures.
    pub singularity_margin: String,
    /// A failure to mark (time, s, and cause).
    pub failure: Option<(f64, String)>,
}

/// One line of a chart.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

impl Series {
    fn new(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            color,
            dashed: false,
            points,
        }
    }

    fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// Colors of the x, y, z (or 1..4) components.
const COLORS: [RGBColor; 6] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];
const REFERENCE_COLOR: RGBColor = RGBColor(90, 90, 90);

fn plot_err(path: &Path, e: impl core::fmt::Display) -> OutputError {
    OutputError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// (min, max) of the finite values, padded; a degenerate range is widened.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo <= hi) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A time-series chart with a linear y axis.
fn linear_chart(
    area: &Area<'_>,
    (title, x_desc, y_desc): (&str, &str, &str),
    x_range: (f64, f64),
    series: &[Series],
    marker: Option<f64>,
    include_zero: bool,
) -> Result<(), String> {
    let zero = include_zero.then_some(0.0);
    let y = range(
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(zero),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, y.0..y.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    draw_series(&mut chart, series)?;
    if let Some(t) = marker {
        let style = ShapeStyle::from(&BLACK).stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(vec![(t, y.0), (t, y.1)], 4, 4, style))
            .map_err(|e| e.to_string())?
            .label("failure")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    legend(&mut chart)
}

/// A time-series chart with a logarithmic y axis (values clamped to ≥ `floor`).
fn log_chart(
    area: &Area<'_>,
    (title, x_desc, y_desc): (&str, &str, &str),
    x_range: (f64, f64),
    series: &[Series],
    floor: f64,
) -> Result<(), String> {
    let clamp = |v: f64| if v.is_finite() { v.max(floor) } else { v };
    let series: Vec<Series> = series
        .iter()
        .map(|s| Series {
            label: s.label.clone(),
            color: s.color,
            dashed: s.dashed,
            points: s.points.iter().map(|&(t, v)| (t, clamp(v))).collect(),
        })
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in series.iter().flat_map(|s| s.points.iter().map(|p| p.1)) {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !(lo <= hi) {
        (lo, hi) = (floor, 1.0);
    }
    if hi <= lo * 10.0 {
        hi = lo * 10.0;
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, (lo / 2.0..hi * 2.0).log_scale())
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    draw_series(&mut chart, &series)?;
    legend(&mut chart)
}

fn draw_series<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    series: &[Series],
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for s in series {
        let style = ShapeStyle::from(&s.color).stroke_width(2);
        let points = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let anno = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 8, 5, style))
                .map_err(|e| e.to_string())?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(|e| e.to_string())?
        };
        anno.label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    Ok(())
}

fn legend<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// Draws `panels` stacked vertically into `path`, under a figure title.
fn figure(
    path: &Path,
    title: &str,
    panels: usize,
    draw: impl FnOnce(&[Area<'_>]) -> Result<(), String>,
) -> Result<(), OutputError> {
    let height = PANEL.1 * panels as u32 + 40;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (PANEL.0, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| plot_err(path, e))?;
        let areas = root.split_evenly((panels, 1));
        draw(&areas).map_err(|e| plot_err(path, e))?;
        root.present().map_err(|e| plot_err(path, e))?;
    }
    write_atomic(path, svg.as_bytes())
}

fn time_range(rows: &[TraceRow]) -> (f64, f64) {
    match (rows.first(), rows.last()) {
        (Some(a), Some(b)) if b.t > a.t => (a.t, b.t),
        (Some(a), _) => (a.t, a.t + 1.0),
        _ => (0.0, 1.0),
    }
}

fn component(rows: &[TraceRow], f: impl Fn(&TraceRow) -> f64) -> Vec<(f64, f64)> {
    rows.iter().map(|r| (r.t, f(r))).collect()
}

/// The file names [`write_run_plots`] writes.
pub const RUN_PLOTS: [&str; 5] = [
    "path.svg",
    "error.svg",
    "attitude.svg",
    "rotors.svg",
    "margins.svg",
];

/// Writes the five figures of a run into `dir`; returns their paths.
pub fn write_run_plots(
    dir: &Path,
    rows: &[TraceRow],
    info: &PlotInfo,
) -> Result<Vec<std::path::PathBuf>, OutputError> {
    let tag = format!("{} · {} controller", info.scenario, info.controller);
    let t = time_range(rows);
    let marker = info.failure.as_ref().map(|f| f.0);
    let paths: Vec<_> = RUN_PLOTS.iter().map(|f| dir.join(f)).collect();

    path_figure(&paths[0], &tag, rows)?;

    figure(&paths[1], &format!("Position error — {tag}"), 3, |a| {
        let world = [
            |r: &TraceRow| r.position_error_world.x,
            |r: &TraceRow| r.position_error_world.y,
            |r: &TraceRow| r.position_error_world.z,
        ];
        let names = ["d_x", "d_y", "d_z"];
        let d: Vec<Series> = (0..3)
            .map(|i| Series::new(names[i], COLORS[i], component(rows, world[i])))
            .collect();
        linear_chart(
            &a[0],
            ("d = r − r_R (world coordinates)", "t (s)", "d (m)"),
            t,
            &d,
            marker,
            false,
        )?;
        let refc = [
            |r: &TraceRow| r.position_error_reference.x,
            |r: &TraceRow| r.position_error_reference.y,
            |r: &TraceRow| r.position_error_reference.z,
        ];
        let names = [
            "d̄_x (along ē_x)",
            "d̄_y (along ē_y)",
            "d̄_z (along ē_z, thrust)",
        ];
        let db: Vec<Series> = (0..3)
            .map(|i| Series::new(names[i], COLORS[i], component(rows, refc[i])))
            .collect();
        linear_chart(
            &a[1],
            ("d̄ = R_Rᵀ d (reference coordinates)", "t (s)", "d̄ (m)"),
            t,
            &db,
            marker,
            false,
        )?;
        let norm = vec![Series::new(
            "‖d‖",
            COLORS[3],
            component(rows, |r| r.position_error_world.norm()),
        )];
        log_chart(
            &a[2],
            ("‖d‖ (log scale)", "t (s)", "‖d‖ (m)"),
            t,
            &norm,
            1e-16,
        )
    })?;

    figure(&paths[2], &format!("Attitude error — {tag}"), 2, |a| {
        let alpha = vec![Series::new(
            "α (tilt of the thrust axis)",
            COLORS[0],
            component(rows, |r| r.tilt_angle),
        )];
        linear_chart(
            &a[0],
            ("tilt error α = ∠(ē_z, e_z)", "t (s)", "α (rad)"),
            t,
            &alpha,
            marker,
            false,
        )?;
        let delta = vec![Series::new(
            "δ (twist about the thrust axis)",
            COLORS[2],
            component(rows, |r| r.twist_angle),
        )];
        linear_chart(
            &a[1],
            ("twist error δ of D = P·Δ", "t (s)", "δ (rad)"),
            t,
            &delta,
            marker,
            false,
        )
    })?;

    figure(&paths[3], &format!("Actuation — {tag}"), 2, |a| {
        let mut f: Vec<Series> = (0..4)
            .map(|i| {
                Series::new(
                    format!("F{}", i + 1),
                    COLORS[i],
                    component(rows, |r| r.rotor_forces[i]),
                )
            })
            .collect();
        let (lo, hi) = info.rotor_limits;
        for (v, name) in [(lo, "F_min"), (hi, "F_max")] {
            if v.is_finite() {
                f.push(Series::new(name, BLACK, vec![(t.0, v), (t.1, v)]).dashed());
            }
        }
        linear_chart(
            &a[0],
            ("rotor forces applied (limits dashed)", "t (s)", "F (N)"),
            t,
            &f,
            marker,
            true,
        )?;
        let thrust = vec![Series::new(
            "f (commanded)",
            COLORS[4],
            component(rows, |r| r.wrench_cmd.thrust),
        )];
        linear_chart(
            &a[1],
            ("commanded thrust", "t (s)", "f (N)"),
            t,
            &thrust,
            marker,
            false,
        )
    })?;

    figure(
        &paths[4],
        &format!("Singularity margins — {tag}"),
        2,
        |a| {
            let ff = vec![Series::new(
                "specific thrust used by the law",
                COLORS[0],
                component(rows, |r| r.diagnostics.free_fall_margin),
            )];
            linear_chart(
                &a[0],
                ("free-fall margin (0 = free fall)", "t (s)", "margin (m/s²)"),
                t,
                &ff,
                marker,
                true,
            )?;
            let sm = vec![Series::new(
                info.singularity_margin.clone(),
                COLORS[2],
                component(rows, |r| r.diagnostics.singularity_margin),
            )];
            linear_chart(
                &a[1],
                ("distance to the law's singular set", "t (s)", "margin (1)"),
                t,
                &sm,
                marker,
                true,
            )
        },
    )?;
    Ok(paths)
}

/// The path against the reference in the x–y, x–z and y–z planes, equal axis scales.
fn path_figure(path: &Path, tag: &str, rows: &[TraceRow]) -> Result<(), OutputError> {
    let mut svg = String::new();
    draw_path_figure(
        SVGBackend::with_string(&mut svg, (1500, 560)).into_drawing_area(),
        path,
        tag,
        rows,
    )?;
    write_atomic(path, svg.as_bytes())
}

/// [`path_figure`]'s drawing into `root` (`path` names the file in errors).
fn draw_path_figure(
    root: Area<'_>,
    path: &Path,
    tag: &str,
    rows: &[TraceRow],
) -> Result<(), OutputError> {
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let root = root
        .titled(
            &format!("Path against the reference — {tag}"),
            ("sans-serif", 22),
        )
        .map_err(|e| plot_err(path, e))?;
    let areas = root.split_evenly((1, 3));
    let planes = [
        (0usize, 1usize, "top view (x–y)"),
        (0, 2, "side view (x–z)"),
        (1, 2, "front view (y–z)"),
    ];
    let axis = ["x (m)", "y (m)", "z (m)"];
    for (area, (i, j, title)) in areas.iter().zip(planes) {
        let actual: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| {
                (
                    r.rigid_body.position_world[i],
                    r.rigid_body.position_world[j],
                )
            })
            .collect();
        let reference: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.position_reference_world[i], r.position_reference_world[j]))
            .collect();
        let xs = range(actual.iter().chain(&reference).map(|p| p.0));
        let ys = range(actual.iter().chain(&reference).map(|p| p.1));
        // Equal scales show shapes truly (a loop looks round); for very elongated views they
        // would flatten everything into a line, so those keep their own ranges.
        let (wx, wy) = (xs.1 - xs.0, ys.1 - ys.0);
        let (xs, ys) = if wx.max(wy) <= 3.0 * wx.min(wy) {
            let half = 0.5 * wx.max(wy);
            let (cx, cy) = (0.5 * (xs.0 + xs.1), 0.5 * (ys.0 + ys.1));
            ((cx - half, cx + half), (cy - half, cy + half))
        } else {
            (xs, ys)
        };
        let draw = || -> Result<(), String> {
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc(axis[i])
                .y_desc(axis[j])
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| e.to_string())?;
            let series = [
                Series::new("reference r_R", REFERENCE_COLOR, reference.clone()).dashed(),
                Series::new("vehicle r", COLORS[2], actual.clone()),
            ];
            draw_series(&mut chart, &series)?;
            if let Some(&start) = actual.first() {
                chart
                    .draw_series(std::iter::once(Circle::new(start, 5, COLORS[0].filled())))
                    .map_err(|e| e.to_string())?
                    .label("start")
                    .legend(|(x, y)| Circle::new((x + 10, y), 4, COLORS[0].filled()));
            }
            legend(&mut chart)
        };
        draw().map_err(|e| plot_err(path, e))?;
    }
    root.present().map_err(|e| plot_err(path, e))
}

/// One controller's rows for the comparison overlay.
pub struct CompareSeries<'a> {
    /// Controller name.
    pub controller: &'a str,
    /// Its rows.
    pub rows: &'a [TraceRow],
}

/// The comparison overlay: ‖d‖ (log), α and the singularity margin of every controller.
pub fn write_compare_plot(
    path: &Path,
    scenario: &str,
    runs: &[CompareSeries<'_>],
) -> Result<(), OutputError> {
    let t = runs
        .iter()
        .map(|r| time_range(r.rows))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
            (a.0.min(b.0), a.1.max(b.1))
        });
    let t = if t.0 < t.1 { t } else { (0.0, 1.0) };
    let per = |f: fn(&TraceRow) -> f64| -> Vec<Series> {
        runs.iter()
            .enumerate()
            .map(|(k, r)| Series::new(r.controller, COLORS[k % COLORS.len()], component(r.rows, f)))
            .collect()
    };
    figure(
        path,
        &format!("Controller comparison — {scenario}"),
        3,
        |a| {
            log_chart(
                &a[0],
                ("position error ‖d‖ (log scale)", "t (s)", "‖d‖ (m)"),
                t,
                &per(|r| r.position_error_world.norm()),
                1e-16,
            )?;
            linear_chart(
                &a[1],
                ("tilt error α", "t (s)", "α (rad)"),
                t,
                &per(|r| r.tilt_angle),
                None,
                false,
            )?;
            linear_chart(
                &a[2],
                (
                    "singularity margin (dynamic: 1 + D_zz, quasi-static: D_zz)",
                    "t (s)",
                    "margin (1)",
                ),
                t,
                &per(|r| r.diagnostics.singularity_margin),
                None,
                true,
            )
        },
    )
}
