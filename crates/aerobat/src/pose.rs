//! `pose.svg`: the flight in 3-D perspective in the style of the paper's Fig. 4 — the reference
//! path (black) and the vehicle's path (green); at `output.pose_frames` evenly spaced instants
//! the vehicle as its body frame (blue arms to the rotor hubs, the e_x arm cyan), the reference
//! attitude R_R as a black frame of the same size at r_R, and each rotor's force as a red line
//! along body e_z from its hub, one drawn arm long at the hover force m·g/4; a floor grid and a
//! vertical axis in metres, a legend, and a red cross where a flight failed.
//!
//! plotters' 3-D charts draw only whole series with one style and cannot mark groups, so this
//! module writes the SVG itself through [`Camera`]'s perspective projection (one focal length
//! for both screen axes: metres have equal scale at equal depth). Every instant is one
//! `<g class="frame" data-t="…">` element, so tools and tests can find them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use aerobat_sim::TraceRow;
use nalgebra::{Rotation3, Vector3};

use crate::output::OutputError;
use crate::view::{Camera, Scene, instants};

/// Canvas size, px: the height is what the scene needs, at most `SIZE.1`, at least `MIN_HEIGHT`.
const SIZE: (f64, f64) = (1100.0, 760.0);
const MIN_HEIGHT: f64 = 420.0;
/// Width kept free for the legend on the left, px.
const LEGEND: f64 = 250.0;
/// Room for the title (top) and the legend (left), px.
const MARGIN: f64 = 40.0;
/// Colours of Fig. 4.
const REFERENCE: &str = "#000000";
const PATH: &str = "#1a9c2a";
const BODY: &str = "#1f4fd8";
const EX_ARM: &str = "#00c8e0";
const THRUST: &str = "#e01010";
const GRID: &str = "#c8c8c8";

/// The file name [`write()`] writes.
pub const FILE: &str = "pose.svg";

/// Writes `pose.svg` of the scene's first track into `dir`; returns its path.
pub fn write(dir: &Path, scene: &Scene<'_>) -> Result<PathBuf, OutputError> {
    let path = dir.join(FILE);
    crate::output::write_atomic(&path, svg(scene).as_bytes())?;
    Ok(path)
}

/// Escapes text for SVG.
fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A "nice" grid step (1, 2 or 5 × 10ᵏ m) giving about `target` lines over `span`.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = (span / target).max(1e-6);
    let k = 10f64.powf(raw.log10().floor());
    let m = raw / k;
    k * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// Projection from world to canvas pixels (the camera scaled and centred to fit the scene).
struct Screen {
    camera: Camera,
    scale: f64,
    offset: (f64, f64),
    height: f64,
}

impl Screen {
    fn fit(camera: Camera, points: &[Vector3<f64>]) -> Self {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in points {
            let (x, y, _) = camera.project(*p);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        let (w, h) = (SIZE.0 - 2.0 * MARGIN - LEGEND, SIZE.1 - 3.0 * MARGIN);
        let scale = (w / (x1 - x0).max(1e-9)).min(h / (y1 - y0).max(1e-9));
        // A wide scene gets a lower canvas instead of empty space.
        let height = (3.0 * MARGIN + scale * (y1 - y0)).clamp(MIN_HEIGHT, SIZE.1);
        let cx = LEGEND + MARGIN + 0.5 * w - scale * 0.5 * (x0 + x1);
        let cy = 2.0 * MARGIN + 0.5 * (height - 3.0 * MARGIN) + scale * 0.5 * (y0 + y1);
        Self {
            camera,
            scale,
            offset: (cx, cy),
            height,
        }
    }

    fn px(&self, p: Vector3<f64>) -> (f64, f64) {
        let (x, y, _) = self.camera.project(p);
        (
            self.offset.0 + self.scale * x,
            self.offset.1 - self.scale * y,
        )
    }
}

fn line(out: &mut String, s: &Screen, a: Vector3<f64>, b: Vector3<f64>, color: &str, width: f64) {
    let (p, q) = (s.px(a), s.px(b));
    let _ = writeln!(
        out,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="{width}"/>"#,
        p.0, p.1, q.0, q.1
    );
}

fn polyline(out: &mut String, s: &Screen, points: &[Vector3<f64>], attrs: &str) {
    let _ = write!(out, r#"<polyline fill="none" {attrs} points=""#);
    for p in points.iter().filter(|p| p.iter().all(|v| v.is_finite())) {
        let (x, y) = s.px(*p);
        let _ = write!(out, "{x:.1},{y:.1} ");
    }
    out.push_str("\"/>\n");
}

fn text(out: &mut String, (x, y): (f64, f64), size: f64, anchor: &str, body: &str) {
    let _ = writeln!(
        out,
        r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}">{}</text>"#,
        xml(body)
    );
}

/// The SVG text of `pose.svg`.
#[must_use]
pub fn svg(scene: &Scene<'_>) -> String {
    let header = |height: f64| {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{height}\" viewBox=\"0 0 {w} {height}\">\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n",
            w = SIZE.0
        )
    };
    let mut out = String::with_capacity(64 * 1024);
    let Some(track) = scene.tracks.first() else {
        out.push_str(&header(SIZE.1));
        text(
            &mut out,
            (SIZE.0 / 2.0, SIZE.1 / 2.0),
            18.0,
            "middle",
            "no trace rows",
        );
        out.push_str("</svg>\n");
        return out;
    };
    let rows = track.rows;
    let (lo, hi) = scene.bounds_world();
    let arm = scene.drawn_arm_length();
    // Room for the frames drawn at the box's edge.
    let (lo, hi) = (lo - Vector3::repeat(arm), hi + Vector3::repeat(arm));
    // One grid step on the floor (x and y), a finer one on the vertical axis when the flight is
    // flat, so a 1 m climb is not drawn in a 4 m box.
    let step = nice_step((hi.x - lo.x).max(hi.y - lo.y), 8.0);
    let z_step = nice_step(hi.z - lo.z, 4.0).min(step);
    let snap = |v: Vector3<f64>, f: fn(f64) -> f64| {
        Vector3::new(
            f(v.x / step) * step,
            f(v.y / step) * step,
            f(v.z / z_step) * z_step,
        )
    };
    let (lo, hi) = (snap(lo, f64::floor), snap(hi, f64::ceil));
    let centre = 0.5 * (lo + hi);
    let camera = Camera::new(
        centre,
        scene.output.view_direction_world(),
        2.5 * (hi - lo).norm(),
    );
    let box_corners = |lo: Vector3<f64>, hi: Vector3<f64>| -> Vec<Vector3<f64>> {
        (0..8)
            .map(|i| {
                Vector3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect()
    };
    let corners = box_corners(lo, hi);
    // The box with room for the axis labels fits the canvas.
    let label_room = Vector3::new(1.3 * step, 1.3 * step, 0.0);
    let screen = Screen::fit(
        camera,
        &box_corners(lo - label_room, hi + label_room + Vector3::z() * z_step),
    );
    out.push_str(&header(screen.height.round()));

    // Floor grid at z = lo.z with metre labels along two edges, and a vertical axis.
    out.push_str("<g class=\"axes\">\n");
    let count = |a: f64, b: f64| ((b - a) / step).round() as i64;
    // Tick labels with the step's decimals (0.15, not 0.15000000000000002).
    let decimals = (-z_step.log10().floor()).max(0.0) as usize;
    let tick = |v: f64| format!("{:.*}", decimals, v + 0.0);
    for i in 0..=count(lo.x, hi.x) {
        let x = lo.x + i as f64 * step;
        line(
            &mut out,
            &screen,
            Vector3::new(x, lo.y, lo.z),
            Vector3::new(x, hi.y, lo.z),
            GRID,
            1.0,
        );
        let p = screen.px(Vector3::new(x, lo.y - 0.4 * step, lo.z));
        text(&mut out, p, 12.0, "middle", &tick(x));
    }
    for j in 0..=count(lo.y, hi.y) {
        let y = lo.y + j as f64 * step;
        line(
            &mut out,
            &screen,
            Vector3::new(lo.x, y, lo.z),
            Vector3::new(hi.x, y, lo.z),
            GRID,
            1.0,
        );
        let p = screen.px(Vector3::new(hi.x + 0.4 * step, y, lo.z));
        text(&mut out, p, 12.0, "middle", &tick(y));
    }
    let p = screen.px(Vector3::new(centre.x, lo.y - 1.2 * step, lo.z));
    text(&mut out, p, 14.0, "middle", "x (m)");
    let p = screen.px(Vector3::new(hi.x + 1.2 * step, centre.y, lo.z));
    text(&mut out, p, 14.0, "middle", "y (m)");
    // The vertical axis at the floor corner drawn leftmost.
    let corner = corners[..4]
        .iter()
        .copied()
        .min_by(|a, b| screen.px(*a).0.total_cmp(&screen.px(*b).0))
        .unwrap_or(lo);
    let top = Vector3::new(corner.x, corner.y, hi.z);
    line(&mut out, &screen, corner, top, "#606060", 1.0);
    for k in 0..=((hi.z - lo.z) / z_step).round() as i64 {
        let z = lo.z + k as f64 * z_step;
        let p = screen.px(Vector3::new(corner.x, corner.y, z));
        let _ = writeln!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#606060"/>"##,
            p.0 - 5.0,
            p.1,
            p.0,
            p.1
        );
        text(&mut out, (p.0 - 8.0, p.1 + 4.0), 12.0, "end", &tick(z));
    }
    let p = screen.px(top);
    text(&mut out, (p.0, p.1 - 10.0), 14.0, "middle", "z (m)");
    out.push_str("</g>\n");

    // Paths.
    let reference: Vec<Vector3<f64>> = rows.iter().map(|r| r.position_reference_world).collect();
    let vehicle: Vec<Vector3<f64>> = rows.iter().map(|r| r.rigid_body.position_world).collect();
    // The reference on top and thinner, so both show where the vehicle has converged.
    polyline(
        &mut out,
        &screen,
        &vehicle,
        &format!(r#"class="vehicle-path" stroke="{PATH}" stroke-width="3""#),
    );
    polyline(
        &mut out,
        &screen,
        &reference,
        &format!(r#"class="reference-path" stroke="{REFERENCE}" stroke-width="1""#),
    );

    // Frames at evenly spaced instants.
    let times: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let ratio = arm / scene.arm_length().max(1e-12);
    for k in instants(&times, scene.output.pose_frames) {
        frame(&mut out, &screen, scene, &rows[k], ratio);
    }

    // Failure marker.
    if let (Some((t, cause)), Some(last)) = (track.failure, rows.last()) {
        let (x, y) = screen.px(last.rigid_body.position_world);
        let _ = writeln!(
            out,
            r#"<g class="failure" data-t="{t}"><path d="M{} {} L{} {} M{} {} L{} {}" stroke="{THRUST}" stroke-width="3"/>"#,
            x - 9.0,
            y - 9.0,
            x + 9.0,
            y + 9.0,
            x - 9.0,
            y + 9.0,
            x + 9.0,
            y - 9.0
        );
        text(
            &mut out,
            (x + 12.0, y - 12.0),
            13.0,
            "start",
            &format!("failed at t = {t:.3} s: {cause}"),
        );
        out.push_str("</g>\n");
    }

    // Title and legend.
    text(
        &mut out,
        (SIZE.0 / 2.0, 28.0),
        20.0,
        "middle",
        &format!(
            "{} · {} controller — poses at {} instants, t = {:.2}…{:.2} s",
            scene.scenario,
            track.controller,
            scene.output.pose_frames,
            times.first().copied().unwrap_or(0.0),
            times.last().copied().unwrap_or(0.0)
        ),
    );
    let legend: [(&str, String); 6] = [
        (REFERENCE, "reference path r_R".into()),
        (PATH, "vehicle path r".into()),
        (BODY, "body frame (arms to the rotors)".into()),
        (EX_ARM, "body e_x arm".into()),
        (REFERENCE, "reference frame R_R at r_R".into()),
        (
            THRUST,
            format!(
                "rotor force along e_z (one arm = {:.3} N = m·g/4)",
                scene.hover_force
            ),
        ),
    ];
    let (x0, mut y) = (16.0, 64.0);
    for (color, label) in &legend {
        let _ = writeln!(
            out,
            r#"<line x1="{x0}" y1="{y}" x2="{}" y2="{y}" stroke="{color}" stroke-width="3"/>"#,
            x0 + 24.0
        );
        text(&mut out, (x0 + 30.0, y + 4.0), 12.0, "start", label);
        y += 18.0;
    }
    text(
        &mut out,
        (x0, y + 4.0),
        12.0,
        "start",
        &format!(
            "frames drawn {ratio:.1}× the true arm of {:.3} m",
            scene.arm_length()
        ),
    );
    text(
        &mut out,
        (x0, y + 22.0),
        12.0,
        "start",
        &format!(
            "view: azimuth {}°, elevation {}°; grid {step} m, vertical ticks {z_step} m",
            scene.output.view_azimuth_deg, scene.output.view_elevation_deg
        ),
    );
    out.push_str("</svg>\n");
    out
}

/// One instant: the reference frame (black), the body frame (blue, e_x arm cyan) and the
/// thrust lines (red), arms `ratio` times their true length.
fn frame(out: &mut String, screen: &Screen, scene: &Scene<'_>, row: &TraceRow, ratio: f64) {
    let _ = writeln!(out, r#"<g class="frame" data-t="{}">"#, row.t);
    let arms = |r: &Rotation3<f64>, p: Vector3<f64>| -> Vec<Vector3<f64>> {
        scene
            .rotor_positions_body
            .iter()
            .map(|hub| p + r * (hub * ratio))
            .collect()
    };
    let a = scene.drawn_arm_length();
    // Reference frame: arms and its ē_x marked by a thicker line.
    let rr = row.world_from_reference;
    let pr = row.position_reference_world;
    out.push_str("<g class=\"reference-frame\">\n");
    for hub in arms(&rr, pr) {
        line(out, screen, pr, hub, REFERENCE, 1.2);
    }
    line(out, screen, pr, pr + rr * Vector3::x() * a, REFERENCE, 2.5);
    line(
        out,
        screen,
        pr,
        pr + rr * Vector3::z() * 0.5 * a,
        REFERENCE,
        1.2,
    );
    out.push_str("</g>\n");
    // Body frame.
    let r = row.rigid_body.world_from_body;
    let p = row.rigid_body.position_world;
    out.push_str("<g class=\"body-frame\">\n");
    let hubs = arms(&r, p);
    for hub in &hubs {
        line(out, screen, p, *hub, BODY, 2.0);
    }
    line(out, screen, p, p + r * Vector3::x() * a, EX_ARM, 3.0);
    out.push_str("</g>\n<g class=\"thrust\">\n");
    let ez = r * Vector3::z();
    for (hub, force) in hubs.iter().zip(row.rotor_forces) {
        if force.is_finite() {
            let length = a * force / scene.hover_force.max(1e-12);
            line(out, screen, *hub, hub + ez * length, THRUST, 1.5);
        }
    }
    out.push_str("</g>\n</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step(10.0, 10.0), 1.0);
        assert_eq!(nice_step(20.0, 8.0), 2.0);
        assert_eq!(nice_step(4.0, 8.0), 0.5);
        assert!((nice_step(0.3, 8.0) - 0.05).abs() < 1e-15);
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(xml("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
