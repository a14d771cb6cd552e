//! [`ScenarioError`]: why a scenario could not be loaded, always naming the key path (e.g.
//! `vehicle.mass`) and what is allowed; and the translation of TOML/serde errors into such
//! messages (the error's byte span is mapped back to the key path it lies in).

use toml::de::{DeTable, DeValue};

/// Why a scenario could not be read, parsed, validated or planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not valid TOML.
    #[error("invalid TOML at line {line}, column {column}: {message}")]
    Syntax {
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        column: usize,
        /// The parser's description.
        message: String,
    },
    /// A key is unknown, has the wrong type, or a required key or table is missing.
    #[error("{path}: {message}")]
    Key {
        /// The key path, e.g. `vehicle.mass` (`<root>` for the top level).
        path: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A value is well typed but not physically valid (non-finite, out of range, inconsistent).
    #[error("{path}: {reason}")]
    Invalid {
        /// The key path.
        path: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The name is neither a built-in scenario nor a `.toml` file.
    #[error(
        "unknown scenario `{name}`: not a built-in scenario ({available}) and not a .toml file"
    )]
    UnknownScenario {
        /// The name given.
        name: String,
        /// The built-in names.
        available: String,
    },
}

impl ScenarioError {
    /// An [`ScenarioError::Invalid`] for `path`.
    pub fn invalid(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// The key path the error names, if any.
    #[must_use]
    pub fn path(&self) -> Option<&str> {
        match self {
            Self::Key { path, .. } | Self::Invalid { path, .. } => Some(path),
            _ => None,
        }
    }
}

/// 1-based line and column of byte `offset` in `src`.
pub(crate) fn line_column(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = src.get(..offset).unwrap_or(src);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Parses `src` as TOML only (no schema), mapping a syntax error to [`ScenarioError::Syntax`].
pub(crate) fn check_syntax(src: &str) -> Result<(), ScenarioError> {
    match DeTable::parse(src) {
        Ok(_) => Ok(()),
        Err(e) => {
            let (line, column) = e.span().map_or((1, 1), |s| line_column(src, s.start));
            Err(ScenarioError::Syntax {
                line,
                column,
                message: e.message().trim().to_string(),
            })
        }
    }
}

/// Maps a schema error of `toml::from_str` to a [`ScenarioError::Key`] naming the key path.
pub(crate) fn from_toml(src: &str, err: &toml::de::Error) -> ScenarioError {
    let path = err
        .span()
        .and_then(|span| locate(src, span.start))
        .unwrap_or_else(|| "<root>".to_string());
    ScenarioError::Key {
        path,
        message: humanize(err.message()),
    }
}

/// Maps a schema error of any serde format to a [`ScenarioError::Key`] naming the key path
/// that `serde_path_to_error` tracked.
pub(crate) fn from_serde<E: core::fmt::Display>(
    err: &serde_path_to_error::Error<E>,
) -> ScenarioError {
    let path = err.path().to_string();
    ScenarioError::Key {
        path: if path == "." {
            "<root>".to_string()
        } else {
            path
        },
        message: humanize(&err.inner().to_string()),
    }
}

/// The deepest key path whose key or value span contains `offset`.
pub(crate) fn locate(src: &str, offset: usize) -> Option<String> {
    let root = DeTable::parse(src).ok()?;
    let mut path = Vec::new();
    if !search_table(root.get_ref(), offset, &mut path) {
        return None;
    }
    // Array indices attach to their key: `points`, `[1]` -> `points[1]`.
    let mut folded = String::new();
    for seg in path {
        if !folded.is_empty() && !seg.starts_with('[') {
            folded.push('.');
        }
        folded.push_str(&seg);
    }
    Some(folded)
}

/// Pushes onto `path` the segments down to the deepest entry of `table` containing `offset`.
fn search_table(table: &DeTable<'_>, offset: usize, path: &mut Vec<String>) -> bool {
    for (key, value) in table.iter() {
        path.push(key.get_ref().to_string());
        if search_value(value.get_ref(), offset, path)
            || key.span().contains(&offset)
            || value.span().contains(&offset)
        {
            return true;
        }
        path.pop();
    }
    false
}

/// Like [`search_table`] for the children of an array or table value.
fn search_value(value: &DeValue<'_>, offset: usize, path: &mut Vec<String>) -> bool {
    match value {
        DeValue::Table(t) => search_table(t, offset, path),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                path.push(format!("[{i}]"));
                if search_value(item.get_ref(), offset, path) || item.span().contains(&offset) {
                    return true;
                }
                path.pop();
            }
            false
        }
        _ => false,
    }
}

/// Rewrites serde's messages in the words of the scenario format.
pub(crate) fn humanize(message: &str) -> String {
    let message = message.trim();
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((_, allowed)) = rest.split_once("`, expected ") {
            let allowed = allowed
                .strip_prefix("one of ")
                .unwrap_or(allowed)
                .replace('`', "");
            return format!("unknown key; allowed keys here: {allowed}");
        }
        return "unknown key".to_string();
    }
    if let Some(rest) = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))
        && let Some((found, expected)) = rest.rsplit_once(", expected ")
    {
        return format!("expected {}, found {}", expected_words(expected), found);
    }
    if let Some(rest) = message.strip_prefix("invalid length ")
        && let Some((len, expected)) = rest.split_once(", expected ")
    {
        return format!(
            "expected {}, found {len} element(s)",
            expected_words(expected)
        );
    }
    message.to_string()
}

fn expected_words(expected: &str) -> String {
    match expected {
        "f64" | "f32" => "a number".to_string(),
        "u64" | "u32" | "usize" => "a non-negative integer".to_string(),
        "a boolean" => "true or false".to_string(),
        "a sequence" => "an array".to_string(),
        "an array of length 3" => "an array of 3 numbers [x, y, z]".to_string(),
        e if e.starts_with("struct ") => "a table".to_string(),
        e => e.to_string(),
    }
}
