//! Reading input files within a size limit: a case file or a data file far
//! larger than any real one (a wrong path, a binary file, a runaway export)
//! is refused with its size before it is read into memory, instead of
//! exhausting the memory.

use std::io::{self, Read as _};
use std::path::Path;

/// Largest case file (TOML) read, bytes: real cases are a few kB.
pub const CASE_FILE_LIMIT: u64 = 1 << 20;

/// Largest data file (CSV curves and tables, Matrix Market compliances,
/// node lists, bore shapes, histories, sweep tables) read, bytes.
pub const DATA_FILE_LIMIT: u64 = 1 << 30;

/// A size in bytes for a message (`3.0 MiB`).
fn size(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["B", "KiB", "MiB", "GiB"];
    let (mut value, mut unit) = (bytes as f64, 0);
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// Reads the text file `path` if it has at most `limit` bytes.
///
/// # Errors
/// The I/O error; [`io::ErrorKind::InvalidData`] for a larger file (saying
/// its size and the limit) or one that is not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> io::Result<String> {
    let file = std::fs::File::open(path)?;
    let too_large = |bytes: String| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "the file has {bytes}, more than the limit of {}",
                size(limit)
            ),
        )
    };
    let len = file.metadata()?.len();
    if len > limit {
        return Err(too_large(size(len)));
    }
    // The length can change while reading (or be unknown: a pipe): read at
    // most one byte past the limit.
    let mut text = String::new();
    file.take(limit + 1).read_to_string(&mut text)?;
    if text.len() as u64 > limit {
        return Err(too_large(format!("more than {}", size(limit))));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_limit_is_refused_with_its_size() {
        let path = std::env::temp_dir().join(format!("bigend-input-{}.csv", std::process::id()));
        std::fs::write(&path, vec![b'x'; 3000]).unwrap();
        assert_eq!(read_text(&path, 3000).unwrap().len(), 3000);
        let e = read_text(&path, 2999).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        assert_eq!(
            e.to_string(),
            "the file has 2.9 KiB, more than the limit of 2.9 KiB"
        );
        let _ = std::fs::remove_file(&path);
        assert_eq!(size(5 << 20), "5.0 MiB");
        assert_eq!(size(12), "12 B");
    }
}
