//! Reading a case file, with one-line errors that name the file, the field and what was
//! expected.

use super::schema::CaseFile;
use std::fmt;
use std::path::{Path, PathBuf};

/// A loaded case: its path and its parsed content.
#[derive(Clone, Debug)]
pub struct Case {
    pub path: PathBuf,
    pub file: CaseFile,
}

impl Case {
    /// Steps between the rows of the case's series: `[output] every`, else every step for a
    /// two-body case, 1/400 of the run for bulk, biaxial and staged cases, 1/1600 for a cyclic
    /// one, 1/4000 for a motion case.
    pub fn series_every(&self, steps: u64) -> u64 {
        use super::schema::CaseKind;
        self.file
            .output
            .every
            .unwrap_or(match self.file.case.kind {
                CaseKind::Bulk
                | CaseKind::Biaxial
                | CaseKind::Staged
                | CaseKind::Silo
                | CaseKind::Pile => (steps / 400).max(1),
                CaseKind::Cyclic => (steps / 1600).max(1),
                CaseKind::Motion => (steps / 4000).max(1),
                _ => 1,
            })
            .max(1)
    }

    pub fn name(&self) -> &str {
        &self.file.case.name
    }
}

/// Bad input in a case file.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// The field, as a dotted path such as `particle[1].radius`; empty for the whole file.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl CaseError {
    pub fn new(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        CaseError {
            file: file.to_path_buf(),
            line: None,
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        // Keep it to one line whatever the parser said.
        let message = self
            .message
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        write!(f, ": {message}")
    }
}

impl std::error::Error for CaseError {}

fn line_of(source: &str, offset: usize) -> usize {
    source[..offset.min(source.len())].matches('\n').count() + 1
}

/// Parses case text; `path` is used in error messages only.
pub fn parse(path: &Path, source: &str) -> Result<Case, CaseError> {
    let de = toml::Deserializer::parse(source).map_err(|e| CaseError {
        file: path.to_path_buf(),
        line: e.span().map(|s| line_of(source, s.start)),
        field: String::new(),
        message: format!("malformed TOML: {}", e.message()),
    })?;
    let file: CaseFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let mut field = e.path().to_string();
        let inner = e.into_inner();
        // Name the missing field itself, not only the table that lacks it.
        if let Some(missing) = inner
            .message()
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'))
        {
            field = if field == "." {
                missing.to_string()
            } else {
                format!("{field}.{missing}")
            };
        }
        let mut line = inner.span().map(|s| line_of(source, s.start));
        // Inside a tagged table (`[contact.normal] model = "…"`) the path and the span stop at
        // the table: find the key whose value the message quotes, and name it.
        if let (Some(span), Some(value)) = (inner.span(), quoted_value(inner.message())) {
            // From the table's header to the next header.
            let first = line_of(source, span.start);
            let table = source
                .lines()
                .skip(first - 1)
                .enumerate()
                .take_while(|(k, l)| *k == 0 || !l.trim_start().starts_with('['))
                .map(|(_, l)| l);
            if let Some((k, key)) = table.enumerate().find_map(|(k, l)| {
                let (key, rhs) = l.split_once('=')?;
                // The value without a trailing comment.
                let rhs = rhs.split(" #").next().unwrap_or(rhs);
                (rhs.trim() == value).then(|| (k, key.trim().to_string()))
            }) {
                if field != "." && !field.ends_with(&key) {
                    field = format!("{field}.{key}");
                    line = Some(first + k);
                }
            }
        }
        CaseError {
            file: path.to_path_buf(),
            line,
            field: if field == "." { String::new() } else { field },
            message: inner.message().to_string(),
        }
    })?;
    Ok(Case {
        path: path.to_path_buf(),
        file,
    })
}

/// The TOML text of the value an "invalid type" message quotes: `string "1000"` is `"1000"`,
/// `integer \`5\`` is `5`.
fn quoted_value(message: &str) -> Option<String> {
    let rest = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))?;
    let (what, _) = rest.split_once(", expected")?;
    let (_, value) = what.split_once(' ')?;
    Some(value.trim_matches('`').to_string())
}

/// Reads and parses a case file.
pub fn load(path: &Path) -> Result<Case, CaseError> {
    let source = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new(path, "", format!("cannot read the case file: {e}")))?;
    parse(path, &source)
}

/// Every `*.toml` case under a directory, sorted by path.
pub fn discover(dir: &Path) -> Result<Vec<PathBuf>, CaseError> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d)
            .map_err(|e| CaseError::new(&d, "", format!("cannot read the case directory: {e}")))?;
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                found.push(p);
            }
        }
    }
    found.sort();
    Ok(found)
}
