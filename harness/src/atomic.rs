//! Writing output files atomically: every output of the harness (summaries,
//! tables, maps, plots, ParaView fields) is written to a temporary file in
//! the folder of its destination, flushed to disk, and renamed over the
//! destination. A run that is killed or interrupted while writing leaves
//! the previous file (or none) and at most a hidden temporary file
//! (`.NAME.tmp-PID-K.EXT`), never a truncated file under the real name.

use core::sync::atomic::{AtomicU64, Ordering};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

use crate::error::Error;

/// A process-wide counter that keeps the temporary names of concurrent
/// writers (sweep points on several threads) apart.
static NEXT: AtomicU64 = AtomicU64::new(0);

/// The temporary path next to `path`: hidden, unique to this process and
/// call, and with the same extension, so that writers that choose their
/// format by extension (PNG, VTK) write the right one.
fn temporary(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(Default::default, |s| s.to_string_lossy());
    let k = NEXT.fetch_add(1, Ordering::Relaxed);
    let mut name = format!(".{stem}.tmp-{}-{k}", std::process::id());
    if let Some(ext) = path.extension() {
        name.push('.');
        name.push_str(&ext.to_string_lossy());
    }
    path.with_file_name(name)
}

/// Writes `path` atomically: `fill` writes the whole content to the
/// temporary path it is given; then the file is synced and renamed to
/// `path`. Creates the folder of `path`. On any error the temporary file is
/// removed and `path` is left as it was.
///
/// # Errors
/// [`Error::Write`] naming `path`.
pub fn replace(path: &Path, fill: impl FnOnce(&Path) -> io::Result<()>) -> Result<(), Error> {
    let fail = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::report::create_dir(dir)?;
    }
    let tmp = temporary(path);
    let written = fill(&tmp)
        .and_then(|()| std::fs::File::open(&tmp)?.sync_all())
        .and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}

/// Writes `bytes` to `path` atomically ([`replace`]).
///
/// # Errors
/// [`Error::Write`] naming `path`.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    replace(path, |tmp| {
        let mut f = std::fs::File::create(tmp)?;
        f.write_all(bytes)?;
        f.flush()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bigend-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let dir = scratch("fail");
        let path = dir.join("summary.json");
        write_bytes(&path, b"old\n").unwrap();
        let e = replace(&path, |tmp| {
            std::fs::write(tmp, b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("summary.json"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"old\n");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["summary.json"], "{names:?}");
        write_bytes(&path, b"new\n").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new\n");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn temporaries_are_hidden_unique_and_keep_the_extension() {
        let a = temporary(Path::new("out/moft.png"));
        let b = temporary(Path::new("out/moft.png"));
        assert_ne!(a, b);
        assert_eq!(a.extension().unwrap(), "png");
        assert!(
            a.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".moft.tmp-")
        );
        assert_eq!(a.parent(), Some(Path::new("out")));
    }
}
