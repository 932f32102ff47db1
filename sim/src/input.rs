//! Errors in what a user gives the engine: scenario, overlay, robot, gains
//! and sensors files, and the flags that set the same values. One type,
//! [`InputError`], holds the key as written, the value as written, the
//! accepted range, and the file and the line and column of the key, so that a
//! message is assembled once, from its parts, where it is shown.
//!
//! A parser reports a problem with its dotted key (`imperfections.noise.alpha`)
//! and no location; [`InputFile::locate`] then fills in the file, the line and
//! column of that key and the value exactly as the file writes it. The
//! accepted ranges are written where the value is checked.

use core::fmt;
use std::path::Path;

use wip_dynamics::InvalidValue;

/// A place in an input file: 1-based line and column (in characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Location {
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1.
    pub column: usize,
}

/// What is wrong with an input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    /// A value outside its accepted range.
    Invalid {
        /// The value as written (in the file, when the file has it).
        written: String,
        /// The accepted values, in words.
        accepted: String,
    },
    /// A key its table does not have.
    UnknownKey {
        /// The keys the table accepts.
        accepted: Vec<&'static str>,
    },
    /// A table or key the input needs and does not have.
    Missing {
        /// What it needs, in words.
        needed: String,
    },
    /// Keys that are each valid but not together: what rule they break.
    Conflict {
        /// The rule, in words.
        rule: String,
    },
    /// Not TOML of the file's shape: the parser's own message.
    Malformed {
        /// The parser's message.
        message: String,
    },
    /// The file cannot be read.
    Unreadable {
        /// The operating system's message.
        message: String,
    },
}

/// An input that cannot be used: which file, which key, what is wrong, where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// The kind of file (`scenario file`, `robot file`, …), or `None` for a
    /// value from a flag or a built-in scenario.
    pub file_kind: Option<&'static str>,
    /// The file's path as given.
    pub path: Option<String>,
    /// The dotted key (`params.m_b`, `--output-rate`), when one key is at fault.
    pub key: Option<String>,
    /// Where the key (or the malformed text) is.
    pub location: Option<Location>,
    /// What is wrong (boxed: an error stays small on the happy path).
    pub problem: Box<Problem>,
}

impl InputError {
    fn new(key: Option<String>, problem: Problem) -> Self {
        InputError {
            file_kind: None,
            path: None,
            key,
            location: None,
            problem: Box::new(problem),
        }
    }

    /// A value of `key` outside `accepted`.
    #[must_use]
    pub fn invalid(
        key: impl Into<String>,
        written: impl fmt::Display,
        accepted: impl Into<String>,
    ) -> Self {
        Self::new(
            Some(key.into()),
            Problem::Invalid {
                written: compact_number(written.to_string()),
                accepted: accepted.into(),
            },
        )
    }

    /// A key its table does not have.
    #[must_use]
    pub fn unknown_key(key: impl Into<String>, accepted: Vec<&'static str>) -> Self {
        Self::new(Some(key.into()), Problem::UnknownKey { accepted })
    }

    /// A table or key that is needed: `key` names it.
    #[must_use]
    pub fn missing(key: impl Into<String>, needed: impl Into<String>) -> Self {
        Self::new(
            Some(key.into()),
            Problem::Missing {
                needed: needed.into(),
            },
        )
    }

    /// Keys that break `rule` together; `key` is the one located.
    #[must_use]
    pub fn conflict(key: impl Into<String>, rule: impl Into<String>) -> Self {
        Self::new(Some(key.into()), Problem::Conflict { rule: rule.into() })
    }

    /// A value outside its range, from the runtime crates' own check, with
    /// its field named under `table` (`parameters`, `motor`, …).
    #[must_use]
    pub fn from_invalid_value(table: &str, error: InvalidValue) -> Self {
        let key = if table.is_empty() {
            error.name.to_string()
        } else {
            format!("{table}.{}", error.name)
        };
        Self::invalid(key, error.value, error.accepted)
    }

    /// The same error with its key under `table` (`params.m_b` for `m_b`).
    #[must_use]
    pub fn under(mut self, table: &str) -> Self {
        self.key = self.key.map(|key| format!("{table}.{key}"));
        self
    }

    /// A file that cannot be read.
    #[must_use]
    pub fn unreadable(file_kind: &'static str, path: &Path, error: &std::io::Error) -> Self {
        InputError {
            file_kind: Some(file_kind),
            path: Some(path.display().to_string()),
            key: None,
            location: None,
            problem: Box::new(Problem::Unreadable {
                message: error.to_string(),
            }),
        }
    }
}

/// A number printed by `Display` (every digit: 1e-300 as 300 of them) in
/// Rust's shorter `Debug` form (`1e-300`); any other text as it is.
fn compact_number(text: String) -> String {
    match text.parse::<f64>() {
        Ok(value) if text.len() > 20 => format!("{value:?}"),
        _ => text,
    }
}

/// `text` with every control character escaped (`\n`, `\u{1b}`), so that
/// text echoed from an input file or a path cannot forge a line of output
/// or send a terminal escape.
#[must_use]
pub fn printable(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut text = String::new();
        self.write(&mut text)?;
        // A malformed file's message spans lines (the parser shows the line
        // and a caret); every other control character is escaped.
        let lines: Vec<String> = text.split('\n').map(printable).collect();
        match &*self.problem {
            Problem::Malformed { .. } => f.write_str(&lines.join("\n")),
            _ => f.write_str(&printable(&text)),
        }
    }
}

impl InputError {
    fn write(&self, f: &mut impl fmt::Write) -> fmt::Result {
        match (&self.path, self.location) {
            (Some(path), Some(Location { line, column })) => write!(f, "{path}:{line}:{column}: ")?,
            (Some(path), None) => write!(f, "{path}: ")?,
            (None, Some(Location { line, column })) => write!(f, "line {line}, column {column}: ")?,
            (None, None) => {}
        }
        let key = self.key.as_deref().unwrap_or("");
        let kind = self.file_kind.unwrap_or("input");
        match &*self.problem {
            Problem::Invalid { written, accepted } => {
                write!(
                    f,
                    "invalid value `{key}` = {written}: accepted values are {accepted}"
                )
            }
            Problem::UnknownKey { accepted } => {
                write!(
                    f,
                    "unknown key `{key}`: accepted keys are {}",
                    accepted.join(", ")
                )
            }
            Problem::Missing { needed } | Problem::Conflict { rule: needed } => f.write_str(needed),
            Problem::Malformed { message } => match &self.key {
                Some(key) => write!(f, "malformed {kind}: `{key}`: {message}"),
                None => write!(f, "malformed {kind}: {message}"),
            },
            Problem::Unreadable { message } => write!(f, "cannot read {kind}: {message}"),
        }
    }
}

impl std::error::Error for InputError {}

/// A value in its accepted range, or an error naming the key, the value and
/// the range (NaN and infinities are never accepted).
pub(crate) fn check_range(
    key: &str,
    value: f64,
    ok: bool,
    accepted: &str,
) -> Result<f64, InputError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(InputError::invalid(key, value, accepted))
    }
}

/// The text of an input file, parsed once to locate keys in it.
pub struct InputFile<'a> {
    kind: &'static str,
    path: Option<String>,
    text: &'a str,
    document: Option<toml_edit::ImDocument<&'a str>>,
}

impl<'a> InputFile<'a> {
    /// The text of a file of `kind`, read from `path` (`None` for text given
    /// directly).
    #[must_use]
    pub fn new(kind: &'static str, path: Option<&str>, text: &'a str) -> Self {
        InputFile {
            kind,
            path: path.map(str::to_string),
            text,
            document: toml_edit::ImDocument::parse(text).ok(),
        }
    }

    /// Reads a file of `kind` into `text`.
    pub fn read(kind: &'static str, path: &Path) -> Result<String, InputError> {
        std::fs::read_to_string(path).map_err(|e| InputError::unreadable(kind, path, &e))
    }

    /// Deserializes the file's schema `T`; a TOML error names its place.
    pub fn deserialize<T: serde::de::DeserializeOwned>(&self) -> Result<T, InputError> {
        toml::from_str(self.text).map_err(|e| {
            let mut error = InputError::new(
                None,
                Problem::Malformed {
                    message: e.message().trim_end().to_string(),
                },
            );
            if let Some(span) = e.span() {
                error.location = Some(self.location_of(span.start));
                error.key = self.key_at(span.start);
            }
            self.locate(error)
        })
    }

    /// The error with this file's kind and path, and where its key has no
    /// location yet, the key's line and column and its value as written.
    #[must_use]
    pub fn locate(&self, mut error: InputError) -> InputError {
        error.file_kind = Some(self.kind);
        error.path.clone_from(&self.path);
        if error.location.is_none() {
            if let Some(key) = &error.key {
                if let Some((key_span, value_span)) = self.spans(key) {
                    error.location = Some(self.location_of(key_span.start));
                    if let (Problem::Invalid { written, .. }, Some(span)) =
                        (&mut *error.problem, value_span)
                    {
                        *written = self.text[span].trim().to_string();
                    }
                }
            }
        }
        error
    }

    /// The spans of a dotted key (the key's own, and its value's where it is a
    /// single value) or of the nearest enclosing table that the file has.
    fn spans(
        &self,
        key: &str,
    ) -> Option<(core::ops::Range<usize>, Option<core::ops::Range<usize>>)> {
        let document = self.document.as_ref()?;
        let mut table: &dyn toml_edit::TableLike = document.as_table();
        let mut found = None;
        for segment in key.split('.') {
            let Some((name, item)) = table.get_key_value(segment) else {
                break;
            };
            let value_span = item.as_value().and_then(toml_edit::Value::span);
            let key_span = name.span().or_else(|| item.span());
            found = key_span.map(|span| (span, value_span));
            match item.as_table_like() {
                Some(inner) => table = inner,
                None => break,
            }
        }
        found
    }

    /// The dotted key whose key or value holds `offset`, if any.
    fn key_at(&self, offset: usize) -> Option<String> {
        fn search(table: &dyn toml_edit::TableLike, offset: usize, path: &mut Vec<String>) -> bool {
            for (name, item) in table.iter() {
                let (key, _) = table.get_key_value(name).expect("a key of the table");
                let holds = |span: Option<core::ops::Range<usize>>| {
                    span.is_some_and(|span| {
                        span.start <= offset && offset < span.end.max(span.start + 1)
                    })
                };
                path.push(name.to_string());
                if let Some(inner) = item.as_table_like() {
                    if search(inner, offset, path) {
                        return true;
                    }
                }
                if holds(key.span()) || holds(item.as_value().and_then(toml_edit::Value::span)) {
                    return true;
                }
                path.pop();
            }
            false
        }
        let document = self.document.as_ref()?;
        let mut path = Vec::new();
        search(document.as_table(), offset, &mut path).then(|| path.join("."))
    }

    fn location_of(&self, offset: usize) -> Location {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }
}

/// Deserializes an array of exactly `N` numbers: more or fewer is refused
/// (serde's fixed-size arrays would drop extra elements without a word).
/// Use with `#[serde(deserialize_with = "exactly")]`.
pub fn exactly<'de, D, const N: usize>(deserializer: D) -> Result<[f64; N], D::Error>
where
    D: serde::Deserializer<'de>,
{
    let values: Vec<f64> = serde::Deserialize::deserialize(deserializer)?;
    let found = values.len();
    values.try_into().map_err(|_| {
        serde::de::Error::custom(format!(
            "an array of exactly {N} numbers, found {found} numbers"
        ))
    })
}

/// [`exactly`] for an optional key (use with `#[serde(default)]`).
pub fn exactly_optional<'de, D, const N: usize>(
    deserializer: D,
) -> Result<Option<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    exactly(deserializer).map(Some)
}
