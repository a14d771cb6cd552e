//! `replay.html`: one self-contained page that animates a [`Scene`] in 3-D — the page
//! (`replay.html` beside this file: plain HTML, CSS and JavaScript drawing on a canvas, no
//! library, nothing fetched at view time) is embedded with `include_str!`, and the trace is
//! embedded into it as JSON in a `<script type="application/json" id="replay-data">` element.
//!
//! Decimation for display: each track holds the rows kept in memory for the plots (every k-th
//! step and the last one, at most `output::PLOT_ROWS`), thinned again to at most
//! [`MAX_FRAMES`] rows by keeping a row when at least span/[`MAX_FRAMES`] of time has passed
//! since the last kept one (the first and last rows always kept, so a failure's instant is
//! exact); numbers are rounded to 5 decimals (0.01 mm, 10 µrad, 10 µN), which keeps a
//! 5-controller comparison of a 15 s flight near 2 MB.
//!
//! The page's readout exposes the current instant in the DOM for tools and tests: the
//! element `#readout-t` holds t, and one `<tr class="vehicle" data-controller="…">` per vehicle
//! carries `data-t`, `data-d-norm`, `data-alpha`, `data-delta`, `data-thrust`,
//! `data-free-fall-margin`, `data-singularity-margin` and `data-ez-dot-ez` (body e_z·world e_z).

use std::path::{Path, PathBuf};

use aerobat_sim::TraceRow;
use nalgebra::UnitQuaternion;

use crate::output::OutputError;
use crate::view::{Scene, Track};

/// The page, with `/*REPLAY_DATA*/` where the JSON goes.
const PAGE: &str = include_str!("replay.html");
/// The placeholder in [`PAGE`].
const PLACEHOLDER: &str = "/*REPLAY_DATA*/";

/// Most rows per track in the page.
pub const MAX_FRAMES: usize = 2000;

/// The file name [`write()`] writes.
pub const FILE: &str = "replay.html";

/// Colours of the vehicles: Fig. 4's blue body and green path when there is one vehicle,
/// one colour per controller in a comparison.
/// (No pure red: that is the thrust lines' colour.)
const PALETTE: [&str; 6] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
];

/// Writes `replay.html` of `scene` into `dir`; returns its path.
pub fn write(dir: &Path, scene: &Scene<'_>) -> Result<PathBuf, OutputError> {
    let path = dir.join(FILE);
    crate::output::write_atomic(&path, html(scene).as_bytes())?;
    Ok(path)
}

/// Rounds to 5 decimals; non-finite values become `None` (JSON `null`).
fn r5(v: f64) -> Option<f64> {
    v.is_finite().then(|| (v * 1e5).round() / 1e5)
}

/// The indices of the rows kept for display (see the module doc).
///
/// # Example
/// ```
/// use aerobat::replay::decimate;
/// let t: Vec<f64> = (0..=10_000).map(|i| i as f64 * 1e-3).collect();
/// let kept = decimate(&t, 100);
/// assert!(kept.len() <= 101 && kept.len() >= 99);
/// assert_eq!((kept[0], *kept.last().unwrap()), (0, 10_000));
/// ```
#[must_use]
pub fn decimate(times: &[f64], max_frames: usize) -> Vec<usize> {
    let (Some(&t0), Some(&t1)) = (times.first(), times.last()) else {
        return Vec::new();
    };
    let gap = (t1 - t0) / max_frames.max(1) as f64;
    let mut kept = vec![0];
    let mut last = t0;
    for (i, &t) in times.iter().enumerate().skip(1) {
        if t - last >= gap * (1.0 - 1e-9) || i + 1 == times.len() {
            kept.push(i);
            last = t;
        }
    }
    if *kept.last().unwrap_or(&0) != times.len() - 1 {
        kept.push(times.len() - 1);
    }
    kept
}

#[derive(serde::Serialize)]
struct Failure<'a> {
    t: f64,
    cause: &'a str,
}

/// One vehicle's columns (flat arrays: `p` is x, y, z per row, `q` w, x, y, z per row).
#[derive(serde::Serialize)]
struct Vehicle<'a> {
    controller: &'a str,
    color: &'a str,
    path_color: &'a str,
    singularity_margin: &'a str,
    failure: Option<Failure<'a>>,
    t: Vec<Option<f64>>,
    p: Vec<Option<f64>>,
    q: Vec<Option<f64>>,
    p_ref: Vec<Option<f64>>,
    q_ref: Vec<Option<f64>>,
    d_norm: Vec<Option<f64>>,
    alpha: Vec<Option<f64>>,
    delta: Vec<Option<f64>>,
    thrust: Vec<Option<f64>>,
    f: Vec<Option<f64>>,
    free_fall_margin: Vec<Option<f64>>,
    singularity_margin_value: Vec<Option<f64>>,
}

#[derive(serde::Serialize)]
struct Data<'a> {
    scenario: &'a str,
    rotors_body: Vec<[f64; 3]>,
    arm_length: f64,
    drawn_arm_length: f64,
    hover_force: f64,
    view_azimuth_deg: f64,
    view_elevation_deg: f64,
    vehicles: Vec<Vehicle<'a>>,
}

fn quaternion(q: &UnitQuaternion<f64>, out: &mut Vec<Option<f64>>) {
    // w ≥ 0, as in the trace CSV.
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    out.extend([q.w, q.i, q.j, q.k].map(|v| r5(s * v)));
}

fn vehicle<'a>(track: &Track<'a>, index: usize, single: bool) -> Vehicle<'a> {
    let times: Vec<f64> = track.rows.iter().map(|r| r.t).collect();
    let rows: Vec<&TraceRow> = decimate(&times, MAX_FRAMES)
        .into_iter()
        .map(|i| &track.rows[i])
        .collect();
    let n = rows.len();
    let mut v = Vehicle {
        controller: track.controller,
        color: if single {
            "#1f4fd8"
        } else {
            PALETTE[index % PALETTE.len()]
        },
        path_color: if single {
            "#1a9c2a"
        } else {
            PALETTE[index % PALETTE.len()]
        },
        singularity_margin: track.singularity_margin,
        failure: track.failure.map(|(t, cause)| Failure { t, cause }),
        t: Vec::with_capacity(n),
        p: Vec::with_capacity(3 * n),
        q: Vec::with_capacity(4 * n),
        p_ref: Vec::with_capacity(3 * n),
        q_ref: Vec::with_capacity(4 * n),
        d_norm: Vec::with_capacity(n),
        alpha: Vec::with_capacity(n),
        delta: Vec::with_capacity(n),
        thrust: Vec::with_capacity(n),
        f: Vec::with_capacity(4 * n),
        free_fall_margin: Vec::with_capacity(n),
        singularity_margin_value: Vec::with_capacity(n),
    };
    for r in rows {
        v.t.push(r5(r.t));
        v.p.extend(r.rigid_body.position_world.iter().map(|&x| r5(x)));
        quaternion(
            &UnitQuaternion::from_rotation_matrix(&r.rigid_body.world_from_body),
            &mut v.q,
        );
        v.p_ref
            .extend(r.position_reference_world.iter().map(|&x| r5(x)));
        quaternion(
            &UnitQuaternion::from_rotation_matrix(&r.world_from_reference),
            &mut v.q_ref,
        );
        v.d_norm.push(r5(r.position_error_world.norm()));
        v.alpha.push(r5(r.tilt_angle));
        v.delta.push(r5(r.twist_angle));
        v.thrust.push(r5(r.wrench_cmd.thrust));
        v.f.extend(r.rotor_forces.iter().map(|&x| r5(x)));
        v.free_fall_margin.push(r5(r.diagnostics.free_fall_margin));
        v.singularity_margin_value
            .push(r5(r.diagnostics.singularity_margin));
    }
    v
}

/// The text of `replay.html`.
#[must_use]
pub fn html(scene: &Scene<'_>) -> String {
    let single = scene.tracks.len() == 1;
    let data = Data {
        scenario: scene.scenario,
        rotors_body: scene
            .rotor_positions_body
            .iter()
            .map(|p| [p.x, p.y, p.z])
            .collect(),
        arm_length: scene.arm_length(),
        drawn_arm_length: scene.drawn_arm_length(),
        hover_force: scene.hover_force,
        view_azimuth_deg: scene.output.view_azimuth_deg,
        view_elevation_deg: scene.output.view_elevation_deg,
        vehicles: scene
            .tracks
            .iter()
            .enumerate()
            .map(|(i, t)| vehicle(t, i, single))
            .collect(),
    };
    let json = serde_json::to_string(&data)
        .expect("the replay data are plain numbers and strings")
        // `</script>` inside a string must not end the element; `<\/` is the same JSON string.
        .replace("</", "<\\/");
    let title = format!("{} — aerobat replay", scene.scenario)
        .replace('&', "&amp;")
        .replace('<', "&lt;");
    PAGE.replacen("<!--TITLE-->", &title, 1)
        .replacen(PLACEHOLDER, &json, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_has_one_placeholder_and_fetches_nothing() {
        assert_eq!(PAGE.matches(PLACEHOLDER).count(), 1);
        assert_eq!(PAGE.matches("<!--TITLE-->").count(), 1);
        for remote in ["http://", "https://", "src=\"//", "import "] {
            assert!(!PAGE.contains(remote), "the page must not load {remote}");
        }
    }

    #[test]
    fn decimation_keeps_the_ends_and_bounds_the_count() {
        assert!(decimate(&[], 10).is_empty());
        assert_eq!(decimate(&[1.0], 10), vec![0]);
        let t: Vec<f64> = (0..4001).map(|i| f64::from(i) * 3.75e-3).collect();
        let kept = decimate(&t, MAX_FRAMES);
        assert!(kept.len() <= MAX_FRAMES + 1, "{}", kept.len());
        assert_eq!(*kept.last().unwrap(), 4000);
        assert!(kept.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn rounding_maps_non_finite_to_null() {
        assert_eq!(r5(1.234_567_89), Some(1.234_57));
        assert_eq!(r5(f64::NAN), None);
        assert_eq!(r5(f64::INFINITY), None);
    }
}
