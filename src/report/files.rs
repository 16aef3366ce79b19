//! Reading and opening files without trusting what is on disk: every input
//! is read with a size limit (so `--vehicle /dev/zero` is an error, not an
//! exhausted memory), no output is opened through a symbolic link, and no
//! output replaces anything but a regular file (so `--out /dev/null` run as
//! root never turns the device into a file).

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::path::Path;

use super::ReportError;

/// The largest text input (a vehicle, requirements or campaign spec file).
pub const MAX_TEXT_INPUT_BYTES: u64 = 1 << 20;

/// Reads at most `max` bytes of `path`: a longer input (or an endless one,
/// a device) is an error naming the file and the limit, read no further.
///
/// # Errors
/// [`ReportError::Io`] naming the file; [`ReportError::TooLarge`].
pub fn read_limited(path: &Path, max: u64) -> Result<Vec<u8>, ReportError> {
    let io = |op, source| ReportError::Io {
        op,
        path: path.to_path_buf(),
        source,
    };
    let f = File::open(path).map_err(|e| io("open", e))?;
    let mut bytes = Vec::new();
    f.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| io("read", e))?;
    if bytes.len() as u64 > max {
        return Err(ReportError::TooLarge {
            path: path.to_path_buf(),
            max_bytes: max,
        });
    }
    Ok(bytes)
}

/// [`read_limited`] as UTF-8 text.
///
/// # Errors
/// As [`read_limited`]; [`ReportError::Io`] with `InvalidData` for text
/// that is not UTF-8.
pub fn read_to_string_limited(path: &Path, max: u64) -> Result<String, ReportError> {
    String::from_utf8(read_limited(path, max)?).map_err(|e| ReportError::Io {
        op: "read",
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()),
    })
}

/// A text input (a vehicle, requirements, manifest or spec file) read
/// within [`MAX_TEXT_INPUT_BYTES`], every failure as an `io::Error` whose
/// message says what went wrong (for the callers whose errors carry an
/// `io::Error` source).
///
/// # Errors
/// The open or read error; `InvalidData` for a larger input or one that is
/// not UTF-8.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    read_text_within(path, MAX_TEXT_INPUT_BYTES)
}

/// [`read_text`] with the limit `max`.
///
/// # Errors
/// As [`read_text`].
pub fn read_text_within(path: &Path, max: u64) -> std::io::Result<String> {
    let f = File::open(path)?;
    let mut bytes = Vec::new();
    f.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {max} bytes: not an input of this program (read no further)"),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()))
}

/// Makes `opts` refuse a symbolic link as the file's last component
/// (`O_NOFOLLOW` on Unix; elsewhere a no-op).
pub fn no_follow(opts: &mut OpenOptions) -> &mut OpenOptions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.custom_flags(libc::O_NOFOLLOW);
    }
    opts
}

/// Opens `path` for appending (created if missing), never through a
/// symbolic link.
///
/// # Errors
/// [`ReportError::Io`] naming the file (a symbolic link is refused by the
/// system: `ELOOP`).
pub fn open_append_no_follow(path: &Path) -> Result<File, ReportError> {
    check_replaceable(path)?;
    no_follow(OpenOptions::new().append(true).create(true))
        .open(path)
        .map_err(|source| ReportError::Io {
            op: "open for append",
            path: path.to_path_buf(),
            source,
        })
}

/// Checks that an output may be written at `path`: nothing is there, or a
/// regular file. A symbolic link, a device, a pipe or a folder in the way
/// is an error naming it (it is never replaced nor written through).
///
/// # Errors
/// [`ReportError::Io`] with `AlreadyExists` naming the path.
pub fn check_replaceable(path: &Path) -> Result<(), ReportError> {
    let kind = match std::fs::symlink_metadata(path) {
        Ok(m) => m.file_type(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            return Err(ReportError::Io {
                op: "inspect",
                path: path.to_path_buf(),
                source,
            })
        }
    };
    if kind.is_file() {
        return Ok(());
    }
    let what = if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_dir() {
        "a directory"
    } else {
        "not a regular file (a device, a pipe or a socket)"
    };
    Err(ReportError::Io {
        op: "replace",
        path: path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::AlreadyExists,
            format!("it is {what}: outputs replace regular files only; remove it or choose another path"),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 21, item 10: an endless input (a device) is read no further
    /// than the limit: an error naming it, not an exhausted memory.
    #[test]
    // Regression test from issue 21.
    fn an_endless_input_stops_at_its_limit() {
        if Path::new("/dev/zero").exists() {
            let e = read_limited(Path::new("/dev/zero"), 1000).unwrap_err();
            assert!(
                e.to_string().contains("/dev/zero") && e.to_string().contains("1000"),
                "{e}"
            );
        }
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a");
        std::fs::write(&f, b"12345").unwrap();
        assert_eq!(read_limited(&f, 5).unwrap(), b"12345");
        assert!(read_limited(&f, 4).is_err());
    }

    /// Outputs never replace a symlink, a device or a folder.
    #[test]
    // Regression test from issue 21.
    fn only_regular_files_are_replaceable() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f");
        assert!(check_replaceable(&f).is_ok(), "nothing there");
        std::fs::write(&f, b"x").unwrap();
        assert!(check_replaceable(&f).is_ok());
        assert!(check_replaceable(dir.path()).is_err());
        #[cfg(unix)]
        {
            let l = dir.path().join("l");
            std::os::unix::fs::symlink(&f, &l).unwrap();
            let e = check_replaceable(&l).unwrap_err().to_string();
            assert!(e.contains("symbolic link"), "{e}");
            assert!(open_append_no_follow(&l).is_err());
            if Path::new("/dev/null").exists() {
                assert!(check_replaceable(Path::new("/dev/null")).is_err());
            }
        }
    }
}
