//! The source line of a CSV record or error.
//!
//! The `csv` reader's own line count skips comment and blank lines, so a
//! record after them would be reported on the wrong line. The record's byte
//! offset gives the line it starts on, once past the line breaks and
//! comment lines the offset may still point at.

/// The 1-based line of `text` on which the CSV item at `position` (of a
/// reader over `text` with `#` comments) starts.
pub(crate) fn line_of(text: &str, position: &csv::Position) -> u64 {
    let bytes = text.as_bytes();
    let mut at = usize::try_from(position.byte())
        .unwrap_or(usize::MAX)
        .min(bytes.len());
    loop {
        match bytes.get(at) {
            Some(b'\n' | b'\r') => at += 1,
            Some(b'#') => {
                at = bytes[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(bytes.len(), |end| at + end + 1);
            }
            _ => break,
        }
    }
    bytes[..at].iter().filter(|&&b| b == b'\n').count() as u64 + 1
}

#[cfg(test)]
mod tests {
    use super::line_of;

    fn lines(text: &str) -> Vec<u64> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .comment(Some(b'#'))
            .flexible(true)
            .from_reader(text.as_bytes());
        reader
            .records()
            .map(|r| line_of(text, r.unwrap().position().unwrap()))
            .collect()
    }

    #[test]
    fn records_after_comment_and_blank_lines_are_on_their_lines() {
        assert_eq!(lines("a,b\n1,2\n"), vec![1, 2]);
        assert_eq!(lines("# c\na,b\n\n# c\n\n1,2\r\n# c\n3,4\n"), vec![2, 6, 8]);
    }
}
