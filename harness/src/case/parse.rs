//! The parsing pass: TOML text to raw tables, and its errors (a syntax error
//! at its source location, an unknown key or a wrong type at its key path).

use super::issue::CaseIssue;
use super::raw::RawCase;

/// Parses `text` into the raw tables.
///
/// # Errors
/// A syntax error, an unknown key or a wrong type, with its location or key
/// path.
pub(super) fn parse(text: &str) -> Result<RawCase, CaseIssue> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_issue(text, &e))?;
    serde_path_to_error::deserialize(de).map_err(|e| serde_issue(text, &e))
}

// Parse errors.

/// `line L, column C` of byte offset `at` in `text` (1-based, columns in characters).
fn location(text: &str, at: usize) -> String {
    let at = at.min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}

/// Collapses a possibly multi-line message into one line.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A TOML syntax error (no key path yet): reported at its source location.
fn toml_issue(text: &str, e: &toml::de::Error) -> CaseIssue {
    let key = e
        .span()
        .map_or_else(|| "syntax".to_owned(), |s| location(text, s.start));
    CaseIssue::new(key, format!("invalid TOML: {}", one_line(e.message())))
}

/// Joins serde_path_to_error segments as `table.key`, `supply[0].kind`.
/// A key as a path segment: bare if TOML writes it bare, else quoted
/// (`""`, `"a b"`), so that no key path is empty or ambiguous.
fn segment(key: &str) -> String {
    if !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
    {
        key.to_owned()
    } else {
        format!("{key:?}")
    }
}

fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&segment(key));
            }
            Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    out
}

/// Rewrites serde's Rust-flavoured type names into TOML terms.
fn friendlier(key: &str, message: &str) -> String {
    if key == "supply" && message.contains("expected a sequence") {
        return "must be an array of tables: write [[supply]], not [supply]".to_owned();
    }
    message
        .replace("expected i64", "expected an integer")
        .replace("expected f64", "expected a number")
        .replace("a sequence", "an array")
        .replace("invalid type: map", "invalid type: table")
        .replace("invalid type: sequence", "invalid type: array")
}

fn serde_issue(text: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> CaseIssue {
    let mut key = key_path(e.path());
    let message = one_line(e.inner().message());
    // `unknown field `x`, expected one of `a`, `b`` at the parent table:
    // report it at the unknown key itself.
    if let Some(rest) = message.strip_prefix("unknown field `")
        && let Some((field, tail)) = rest.split_once('`')
    {
        // serde_path_to_error usually has the unknown key in the path already.
        let field = segment(field);
        if !(key == field || key.ends_with(&format!(".{field}"))) {
            if !key.is_empty() {
                key.push('.');
            }
            key.push_str(&field);
        }
        let tail = tail.trim_start_matches(',').trim();
        let message = if tail.is_empty() {
            "unknown key".to_owned()
        } else {
            format!("unknown key ({tail})")
        };
        return CaseIssue::new(key, message);
    }
    let message = friendlier(&key, &message);
    if key.is_empty() {
        key = e
            .inner()
            .span()
            .map_or_else(|| "case file".to_owned(), |s| location(text, s.start));
    }
    CaseIssue::new(key, message)
}

#[cfg(test)]
mod tests {
    use crate::case::tests::{BASE, issue, with};

    #[test]
    fn serde_errors_name_the_key() {
        let e = issue(&with("viscosity = 0.01", "viscosty = 0.01"));
        assert_eq!(e.key, "lubricant.viscosty");
        assert!(e.message.starts_with("unknown key (expected"), "{e}");
        let e = issue(&format!("{BASE}\n[extra]\nx = 1\n"));
        assert_eq!(e.key, "extra");
        let e = issue(&with("diameter = 0.05", "diameter = \"big\""));
        assert_eq!(e.key, "bearing.diameter");
        assert!(e.message.contains("invalid type"), "{e}");
        let e = issue(&with("axial = 40", "axial = 40.5"));
        assert_eq!(e.key, "grid.axial");
        let e = issue(&with("angle_deg = 180.0", "angle_deg = 180.0\ndepth = 1"));
        assert_eq!(e.key, "supply[0].depth");
        let e = issue(&format!(
            "grid = 5\n{}",
            with("[grid]\ncircumferential = 120\naxial = 40", "")
        ));
        assert_eq!(e.key, "grid");
        assert!(e.message.contains("expected a table"), "{e}");
    }

    #[test]
    fn syntax_errors_give_a_location() {
        let e = issue("[case]\nname = \"x\"\nkind = = 3\n");
        assert!(e.key.starts_with("line 3, column"), "{e}");
        assert!(!e.message.contains('\n'));
        let e = issue("[case]\nname = \"x\"\nname = \"y\"\n");
        assert!(e.key.starts_with("line 3"), "{e}");
    }
}
