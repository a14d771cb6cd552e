//! What the 3-D pictures of a flight show and from where: the scenario's `[output]` table
//! ([`OutputSpec`]: how many instants `pose.svg` draws and the view direction, also the replay's
//! initial view), the [`Scene`] that `pose.svg` and `replay.html` both draw (the trace rows of one
//! or several vehicles, the rotor positions and the hover force that scales the thrust lines),
//! and the [`Camera`]: a perspective projection looking at the scene's centre from the view
//! direction, with one focal length for both screen axes so that metres have equal scale.

use aerobat_plant::{RotorGeometry, VehicleSpec};
use aerobat_sim::TraceRow;
use nalgebra::Vector3;

pub use aerobat_scenario::pictures::{MAX_POSE_FRAMES, OutputSpec};

/// One vehicle's flight in a scene.
#[derive(Debug, Clone, Copy)]
pub struct Track<'a> {
    /// The controller that flew it.
    pub controller: &'a str,
    /// Its trace rows, time order (the thinned copy kept for the plots).
    pub rows: &'a [TraceRow],
    /// Where it failed (time, s, and cause), if it did.
    pub failure: Option<(f64, &'a str)>,
    /// What the singularity margin measures for this controller.
    pub singularity_margin: &'a str,
}

/// What the 3-D pictures draw: one or more vehicles tracking one reference.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Rotor hub positions, body coordinates, m.
    pub rotor_positions_body: [Vector3<f64>; 4],
    /// m·g/4: each rotor's force in hover, N (a thrust line of this force is one arm long).
    pub hover_force: f64,
    /// Frames and view.
    pub output: OutputSpec,
    /// The vehicles (at least one for anything to be drawn).
    pub tracks: Vec<Track<'a>>,
}

impl<'a> Scene<'a> {
    /// A scene of `vehicle` (true geometry and mass) flying `tracks`.
    #[must_use]
    pub fn new(
        scenario: &'a str,
        vehicle: &VehicleSpec,
        output: OutputSpec,
        tracks: Vec<Track<'a>>,
    ) -> Self {
        let rotor_positions_body = RotorGeometry::layout(
            vehicle.layout,
            vehicle.arm_length,
            vehicle.torque_coefficient,
        )
        .map_or_else(
            // A validated vehicle always has a geometry; this keeps the picture drawable anyway.
            |_| {
                let a = vehicle.arm_length;
                [
                    Vector3::new(a, 0.0, 0.0),
                    Vector3::new(0.0, a, 0.0),
                    Vector3::new(-a, 0.0, 0.0),
                    Vector3::new(0.0, -a, 0.0),
                ]
            },
            |g| g.positions_body,
        );
        Self {
            scenario,
            rotor_positions_body,
            hover_force: vehicle.mass * aerobat_core::standard_gravity().norm() / 4.0,
            output,
            tracks,
        }
    }

    /// The largest rotor arm, m.
    #[must_use]
    pub fn arm_length(&self) -> f64 {
        self.rotor_positions_body
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max)
    }

    /// The axis-aligned box (lo, hi) around every finite vehicle and reference position, m.
    #[must_use]
    pub fn bounds_world(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for row in self.tracks.iter().flat_map(|t| t.rows) {
            for p in [row.rigid_body.position_world, row.position_reference_world] {
                if p.iter().all(|v| v.is_finite()) {
                    lo = lo.inf(&p);
                    hi = hi.sup(&p);
                }
            }
        }
        if !(lo.x <= hi.x) {
            return (Vector3::repeat(-1.0), Vector3::repeat(1.0));
        }
        (lo, hi)
    }

    /// The length the vehicle's arms are drawn with, m: the true arm, enlarged to 4 % of the
    /// scene's diagonal when that is longer (a 0.17 m arm would vanish in a 20 m scene).
    #[must_use]
    pub fn drawn_arm_length(&self) -> f64 {
        let (lo, hi) = self.bounds_world();
        let a = self.arm_length();
        a.max(0.04 * (hi - lo).norm()).max(1e-3)
    }
}

/// A perspective camera looking at `target` from `distance` along a view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye_world: Vector3<f64>,
    right_world: Vector3<f64>,
    up_world: Vector3<f64>,
    forward_world: Vector3<f64>,
}

impl Camera {
    /// A camera at `target + distance·view_direction` looking at `target`, world z up on
    /// screen (world x when looking straight up or down).
    ///
    /// # Example
    /// ```
    /// use aerobat::view::Camera;
    /// use nalgebra::Vector3;
    /// let cam = Camera::new(Vector3::zeros(), Vector3::new(0.0, -1.0, 0.0), 10.0);
    /// let (x, y, depth) = cam.project(Vector3::new(1.0, 0.0, 2.0));
    /// assert!((x - 0.1).abs() < 1e-12 && (y - 0.2).abs() < 1e-12 && (depth - 10.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn new(target: Vector3<f64>, view_direction: Vector3<f64>, distance: f64) -> Self {
        let forward_world = -view_direction.normalize();
        let side = forward_world.cross(&Vector3::z());
        let right_world = if side.norm() > 1e-9 {
            side.normalize()
        } else {
            forward_world.cross(&Vector3::x()).normalize()
        };
        let up_world = right_world.cross(&forward_world);
        Self {
            eye_world: target - forward_world * distance,
            right_world,
            up_world,
            forward_world,
        }
    }

    /// (x/depth, y/depth, depth): screen coordinates (y up) at unit focal length and the depth
    /// along the view axis, m. Points behind the eye have depth ≤ 0.
    #[must_use]
    pub fn project(&self, p_world: Vector3<f64>) -> (f64, f64, f64) {
        let q = p_world - self.eye_world;
        let depth = q.dot(&self.forward_world);
        (
            q.dot(&self.right_world) / depth,
            q.dot(&self.up_world) / depth,
            depth,
        )
    }
}

/// The rows at `n` evenly spaced instants of a track: the first row, the last row and the rows
/// nearest to the instants in between (indices, ascending; empty when there are no rows).
///
/// # Example
/// ```
/// use aerobat::view::instants;
/// let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// assert_eq!(instants(&t, 3), vec![0, 5, 10]);
/// assert_eq!(instants(&t, 1), vec![10]);
/// ```
#[must_use]
pub fn instants(times: &[f64], n: usize) -> Vec<usize> {
    let (Some(&t0), Some(&t1)) = (times.first(), times.last()) else {
        return Vec::new();
    };
    if n <= 1 {
        return vec![times.len() - 1];
    }
    (0..n)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / (n - 1) as f64;
            let k = times.partition_point(|&s| s < t).min(times.len() - 1);
            if k > 0 && (t - times[k - 1]) < (times[k] - t) {
                k - 1
            } else {
                k
            }
        })
        .collect()
}

impl<'a> Track<'a> {
    /// The track of a run drawn by the plots with `info`.
    #[must_use]
    pub fn from_plot_info(info: &'a crate::plot::PlotInfo, rows: &'a [TraceRow]) -> Self {
        Self {
            controller: &info.controller,
            rows,
            failure: info.failure.as_ref().map(|(t, c)| (*t, c.as_str())),
            singularity_margin: &info.singularity_margin,
        }
    }
}
