//! [`CaseIssue`], the error of a case file, and the number format of its
//! messages.

use core::fmt;

/// One problem found in a case file: where (a key path such as
/// `bearing.radial_clearance`, or `line 3, column 7` for a syntax error) and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseIssue {
    /// Key path (`table.key`, `supply[0].diameter`) or source location.
    pub key: String,
    /// What is wrong, one line.
    pub message: String,
}

impl CaseIssue {
    /// An issue at `key`. Control characters (line breaks among them) that
    /// either quotes from the input are escaped, so the issue stays one line.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: escape_controls(key.into()),
            message: escape_controls(message.into()),
        }
    }

    pub(super) fn missing(key: &str) -> Self {
        Self::new(key, "missing required key")
    }

    pub(super) fn missing_table(key: &str) -> Self {
        Self::new(key, "missing required table")
    }
}

impl fmt::Display for CaseIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

impl core::error::Error for CaseIssue {}

/// `text` with its control characters escaped (`\r`, `\n`, `\u{1b}`), so
/// that a message quoting the input stays on one line.
pub(crate) fn escape_controls(text: String) -> String {
    if !text.chars().any(char::is_control) {
        return text;
    }
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Formats a number the way error messages show it: shortest round-trip
/// digits, exponent notation (two-digit exponent, `-5e-05`) outside
/// `[1e-4, 1e16)`.
pub fn fmt_number(x: f64) -> String {
    if x.is_nan() {
        return "nan".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    let a = x.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) {
        return format!("{x}");
    }
    two_digit_exponent(format!("{x:e}"))
}

/// A number in Rust's exponent notation (`-5e-5`, `1.25e20`) with a signed
/// two-digit exponent (`-5e-05`, `1.25e+20`).
pub(crate) fn two_digit_exponent(s: String) -> String {
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let (sign, digits) = exp.strip_prefix('-').map_or(("+", exp), |d| ("-", d));
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_format() {
        assert_eq!(fmt_number(-5e-5), "-5e-05");
        assert_eq!(fmt_number(0.0), "0");
        assert_eq!(fmt_number(1.5), "1.5");
        assert_eq!(fmt_number(3000.0), "3000");
        assert_eq!(fmt_number(1.25e20), "1.25e+20");
        assert_eq!(fmt_number(f64::NAN), "nan");
        assert_eq!(fmt_number(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn issues_stay_on_one_line() {
        let issue = CaseIssue::new("bearing.\"a\nb\"", "found `x\ry`");
        assert_eq!(issue.to_string(), r#"bearing."a\nb": found `x\ry`"#);
        assert_eq!(escape_controls("θ = 1°".into()), "θ = 1°");
    }
}
