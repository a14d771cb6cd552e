//! The `[output]` table of a scenario: how the CLI pictures a flight — how many instants
//! `pose.svg` draws and the direction the 3-D pictures look from (also the replay's initial
//! view). Part of the schema so that a scenario file is checked whole, whoever reads it.

use nalgebra::Vector3;

use crate::ScenarioError;

/// The `[output]` table of a scenario file: how the flight is pictured.
///
/// # Example
/// ```
/// use aerobat_scenario::OutputSpec;
/// let spec: OutputSpec = toml::from_str("pose_frames = 6").unwrap();
/// assert_eq!(spec.pose_frames, 6);
/// assert!(spec.validated().is_ok());
/// let bad: OutputSpec = toml::from_str("view_elevation_deg = 120.0").unwrap();
/// assert_eq!(bad.validated().unwrap_err().path(), Some("output.view_elevation_deg"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OutputSpec {
    /// Number of evenly spaced instants at which `pose.svg` draws the vehicle and reference
    /// frames (the first at the start, the last at the end of the flight), 1 to 100.
    pub pose_frames: usize,
    /// Azimuth of the viewer seen from the scene's centre, degrees from world x towards world y.
    pub view_azimuth_deg: f64,
    /// Elevation of the viewer above the world x–y plane, degrees in [−90, 90].
    pub view_elevation_deg: f64,
}

impl Default for OutputSpec {
    /// 8 instants, seen from azimuth −60°, elevation 25°.
    fn default() -> Self {
        Self {
            pose_frames: 8,
            view_azimuth_deg: -60.0,
            view_elevation_deg: 25.0,
        }
    }
}

/// Most instants `pose.svg` draws.
pub const MAX_POSE_FRAMES: usize = 100;

impl OutputSpec {
    /// Checks every key; the error names it (`output.<key>`).
    pub fn validated(self) -> Result<Self, ScenarioError> {
        if !(1..=MAX_POSE_FRAMES).contains(&self.pose_frames) {
            return Err(ScenarioError::invalid(
                "output.pose_frames",
                format!(
                    "must be between 1 and {MAX_POSE_FRAMES}, got {}",
                    self.pose_frames
                ),
            ));
        }
        if !self.view_azimuth_deg.is_finite() {
            return Err(ScenarioError::invalid(
                "output.view_azimuth_deg",
                format!("must be a finite number, got {}", self.view_azimuth_deg),
            ));
        }
        if !(self.view_elevation_deg.abs() <= 90.0) {
            return Err(ScenarioError::invalid(
                "output.view_elevation_deg",
                format!(
                    "must be between -90 and 90 degrees, got {}",
                    self.view_elevation_deg
                ),
            ));
        }
        Ok(self)
    }

    /// The unit vector from the scene's centre towards the viewer, world coordinates.
    #[must_use]
    pub fn view_direction_world(&self) -> Vector3<f64> {
        let (az, el) = (
            self.view_azimuth_deg.to_radians(),
            self.view_elevation_deg.to_radians(),
        );
        Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin())
    }
}
