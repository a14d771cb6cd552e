//! What the configuration types of the library crates share (`std` only): [`ConfigError`], the
//! one error their `validate`/`build` methods return — a key relative to the configuration value
//! (`radius`, `points[1]`, `inertia[0][2]`) and what is wrong with it, in the words a file's
//! author reads — the range checks that produce it, and (with the `serde` feature) the file forms
//! of 3-vectors (the modules `vec3` and `vec3_seq`), so that every crate reads `[x, y, z]` the
//! same way and refuses a list of another length with that length.

use nalgebra::Vector3;

/// A configuration value that cannot be built: `key` names it relative to the configuration
/// (empty when the whole value is meant), `reason` says what is wrong and what is allowed. A
/// caller that read the configuration from a table prefixes its own path ([`ConfigError::path_in`]).
///
/// # Example
/// ```
/// use aerobat_core::config::{ConfigError, positive};
/// let err: ConfigError = positive("radius", -1.0).unwrap_err();
/// assert_eq!(err.key, "radius");
/// assert_eq!(err.reason, "must be positive, got -1");
/// assert_eq!(err.path_in("trajectory"), "trajectory.radius");
/// assert_eq!(err.to_string(), "radius: must be positive, got -1");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", if key.is_empty() { reason.clone() } else { format!("{key}: {reason}") })]
pub struct ConfigError {
    /// The key relative to the configuration value (`""` for the value itself).
    pub key: String,
    /// What is wrong and what is allowed.
    pub reason: String,
}

impl ConfigError {
    /// An error for `key`.
    pub fn new(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// The error with `key` (a field holding the failing value) prepended to its key.
    ///
    /// # Example
    /// ```
    /// let err = aerobat_core::config::ConfigError::new("[2]", "must be finite").under("center");
    /// assert_eq!(err.key, "center[2]");
    /// ```
    #[must_use]
    pub fn under(mut self, key: &str) -> Self {
        self.key = join(key, &self.key);
        self
    }

    /// The full key path when the configuration was read from the table at `table`.
    #[must_use]
    pub fn path_in(&self, table: &str) -> String {
        join(table, &self.key)
    }
}

/// `outer.inner`, `outer[i]` for an index, or either alone when the other is empty.
fn join(outer: &str, inner: &str) -> String {
    match (outer.is_empty(), inner.is_empty()) {
        (_, true) => outer.to_string(),
        (true, false) => inner.to_string(),
        (false, false) if inner.starts_with('[') => format!("{outer}{inner}"),
        (false, false) => format!("{outer}.{inner}"),
    }
}

/// `v` for a message: plain decimals for ordinary magnitudes, `{:e}` for the rest, so that
/// 1e308 or 5e-324 do not print as 300 digits.
///
/// # Example
/// ```
/// assert_eq!(aerobat_core::config::short(1e308), "1e308");
/// assert_eq!(aerobat_core::config::short(0.5), "0.5");
/// ```
#[must_use]
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `v` with at most three decimals, trailing zeros dropped, for one-line descriptions.
///
/// # Example
/// ```
/// assert_eq!(aerobat_core::config::brief(1.2247), "1.225");
/// assert_eq!(aerobat_core::config::brief(2.0), "2");
/// ```
#[must_use]
pub fn brief(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A vector as `(x, y, z)` with [`brief`] components.
#[must_use]
pub fn brief_vector(v: &Vector3<f64>) -> String {
    format!("({}, {}, {})", brief(v.x), brief(v.y), brief(v.z))
}

/// `v` if it is finite.
///
/// # Example
/// ```
/// assert!(aerobat_core::config::finite("phase", f64::NAN).unwrap_err().reason.contains("finite"));
/// ```
pub fn finite(key: &str, v: f64) -> Result<f64, ConfigError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ConfigError::new(
            key,
            format!("must be a finite number, got {}", short(v)),
        ))
    }
}

/// `v` if it is finite and positive.
///
/// # Example
/// ```
/// assert_eq!(aerobat_core::config::positive("dt", 1e-3), Ok(1e-3));
/// ```
pub fn positive(key: &str, v: f64) -> Result<f64, ConfigError> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(
            key,
            format!("must be positive, got {}", short(v)),
        ))
    }
}

/// `v` if it is finite and not negative.
///
/// # Example
/// ```
/// assert!(aerobat_core::config::non_negative("drag", -0.1).is_err());
/// ```
pub fn non_negative(key: &str, v: f64) -> Result<f64, ConfigError> {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(ConfigError::new(
            key,
            format!("must not be negative, got {}", short(v)),
        ))
    }
}

/// `v` if every component is finite (the key of a bad one is `key[i]`).
///
/// # Example
/// ```
/// use aerobat_core::nalgebra::Vector3;
/// let err = aerobat_core::config::vector("center", &Vector3::new(0.0, f64::INFINITY, 1.0)).unwrap_err();
/// assert_eq!(err.key, "center[1]");
/// ```
pub fn vector(key: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, ConfigError> {
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *c)?;
    }
    Ok(*v)
}

/// `v` if it is finite and not (nearly) zero, so that it can be normalized.
///
/// # Example
/// ```
/// use aerobat_core::nalgebra::Vector3;
/// assert!(aerobat_core::config::direction("normal", &Vector3::zeros()).is_err());
/// ```
pub fn direction(key: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, ConfigError> {
    let v = vector(key, v)?;
    let n = v.norm();
    if n > 1e-9 && n.is_finite() {
        Ok(v)
    } else {
        Err(ConfigError::new(key, "must be a non-zero direction"))
    }
}

/// The file form of a 3-vector, for `#[serde(with = "aerobat_core::config::vec3")]`: exactly
/// three numbers `[x, y, z]` (a longer or shorter list is refused with its length).
#[cfg(feature = "serde")]
pub mod vec3 {
    use nalgebra::Vector3;
    use serde::de::{self, Deserializer, SeqAccess, Visitor};

    /// Reads `[x, y, z]`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vector3<f64>, D::Error> {
        d.deserialize_seq(Vec3Visitor)
    }

    /// Writes `[x, y, z]`.
    pub fn serialize<S: serde::Serializer>(v: &Vector3<f64>, s: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&[v.x, v.y, v.z], s)
    }

    struct Vec3Visitor;

    impl<'de> Visitor<'de> for Vec3Visitor {
        type Value = Vector3<f64>;
        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("an array of length 3")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vector3<f64>, A::Error> {
            let mut v = [0.0; 3];
            let mut len = 0;
            while let Some(x) = seq.next_element::<f64>()? {
                if let Some(slot) = v.get_mut(len) {
                    *slot = x;
                }
                len += 1;
            }
            if len == 3 {
                Ok(Vector3::from(v))
            } else {
                Err(de::Error::invalid_length(len, &self))
            }
        }
    }

    /// A 3-vector as an element of a list (its own index in the error path).
    pub(super) struct Element(pub Vector3<f64>);

    impl<'de> serde::Deserialize<'de> for Element {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            deserialize(d).map(Element)
        }
    }
}

/// The file form of a list of 3-vectors, `[[x, y, z], ...]`, for
/// `#[serde(with = "aerobat_core::config::vec3_seq")]`.
#[cfg(feature = "serde")]
pub mod vec3_seq {
    use nalgebra::Vector3;
    use serde::de::Deserializer;

    /// Reads `[[x, y, z], ...]`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vector3<f64>>, D::Error> {
        let list: Vec<super::vec3::Element> = serde::Deserialize::deserialize(d)?;
        Ok(list.into_iter().map(|e| e.0).collect())
    }

    /// Writes `[[x, y, z], ...]`.
    pub fn serialize<S: serde::Serializer>(v: &[Vector3<f64>], s: S) -> Result<S::Ok, S::Error> {
        let rows: Vec<[f64; 3]> = v.iter().map(|p| [p.x, p.y, p.z]).collect();
        serde::Serialize::serialize(&rows, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_key_and_the_value() {
        assert_eq!(finite("a", 1.0), Ok(1.0));
        assert_eq!(
            finite("a", f64::NAN).unwrap_err().reason,
            "must be a finite number, got NaN"
        );
        assert_eq!(
            positive("a", 0.0).unwrap_err().reason,
            "must be positive, got 0"
        );
        assert_eq!(
            positive("a", -1e308).unwrap_err().reason,
            "must be positive, got -1e308"
        );
        assert_eq!(non_negative("a", 0.0), Ok(0.0));
        assert_eq!(
            non_negative("a", -2.0).unwrap_err().reason,
            "must not be negative, got -2"
        );
        assert_eq!(
            direction("d", &Vector3::new(0.0, 0.0, 1e-12))
                .unwrap_err()
                .reason,
            "must be a non-zero direction"
        );
        assert_eq!(
            direction("d", &Vector3::new(0.0, f64::NAN, 1.0))
                .unwrap_err()
                .key,
            "d[1]"
        );
    }

    #[test]
    fn keys_join_into_paths() {
        let e = ConfigError::new("", "bad");
        assert_eq!(e.path_in("trajectory"), "trajectory");
        assert_eq!(e.to_string(), "bad");
        let e = ConfigError::new("[1]", "bad").under("points");
        assert_eq!(e.path_in("trajectory"), "trajectory.points[1]");
        assert_eq!(e.under("").key, "points[1]");
    }
}
