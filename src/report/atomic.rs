//! Atomic and crash-safe file writers.
//!
//! [`write_atomic`] writes a whole file so that a reader (or a crash) sees
//! either the old content or the new content, never a half file: the bytes go
//! to a temporary file in the *same directory* (so the final rename never
//! crosses a file system), the temporary file is fsynced, renamed over the
//! target, and the directory is fsynced (POSIX rename is atomic).
//!
//! [`CsvAppender`] is the streaming counterpart for campaigns: one row at a
//! time, flushed after every row. The commit rule is *a row exists when its
//! terminating newline is in the file*; [`CsvAppender::open_resume`] drops a
//! torn final row left by a crash and continues after the last complete one.
//!
//! [`FileSet`] writes several files that belong together (a flight's CSV,
//! plot and JSON) so that a failure leaves the previous set in place rather
//! than a mix of new and old files.
//!
//! Temporary names are `.<name>.tmp.<pid>.<n>`; a process killed while
//! writing leaves them behind, and [`remove_stale_temp_files`] removes them
//! from a folder its caller owns (a campaign folder under its lock).

use std::fs::{self, File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::ReportError;

/// Distinguishes temporary files of concurrent writers in one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

pub(super) fn io_err<'a>(
    op: &'static str,
    path: &'a Path,
) -> impl FnOnce(std::io::Error) -> ReportError + 'a {
    move |source| ReportError::Io {
        op,
        path: path.to_path_buf(),
        source,
    }
}

/// The directory that holds `path` (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Creates the parent directories of `path` if they are missing.
fn create_parent(path: &Path) -> Result<(), ReportError> {
    let dir = parent_dir(path);
    fs::create_dir_all(dir).map_err(io_err("create directory", dir))
}

/// Creates the output directory `dir` and its missing parents (a no-op if it
/// exists), so that a command can fail on an unusable `--out` before it
/// writes anything.
///
/// # Errors
/// [`ReportError::Io`] naming `dir` (not writable, or a file of that name).
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// imcpitch::report::create_output_dir(dir.path().join("a/b")).unwrap();
/// assert!(dir.path().join("a/b").is_dir());
/// ```
pub fn create_output_dir(dir: impl AsRef<Path>) -> Result<(), ReportError> {
    let dir = dir.as_ref();
    fs::create_dir_all(dir).map_err(io_err("create output directory", dir))
}

/// Fsyncs a directory so that a rename or a new file in it is durable.
/// Best effort: some file systems refuse to open a directory for sync.
fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Writes `bytes` to `path` atomically: temp file in the same directory,
/// fsync, rename, fsync of the directory. Missing parent directories are
/// created.
///
/// # Errors
/// [`ReportError::Io`] naming `path` (or the directory that could not be
/// created). On error the target is untouched and no temporary file remains.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("results/run-1/summary.md");
/// imcpitch::report::write_atomic(&path, b"# Summary\n").unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"# Summary\n");
/// ```
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), ReportError> {
    let path = path.as_ref();
    write_atomic_with(path, |w| w.write_all(bytes).map_err(io_err("write", path)))
}

/// [`write_atomic`] of what `write` writes, streamed into the temporary
/// file (through a buffer) rather than assembled in memory first: a large
/// table costs its buffer, not its size.
///
/// # Errors
/// `write`'s, and [`ReportError::Io`] as [`write_atomic`]. On error the
/// target is untouched and no temporary file remains.
pub fn write_atomic_with(
    path: impl AsRef<Path>,
    write: impl FnOnce(&mut dyn Write) -> Result<(), ReportError>,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    let file_name = path.file_name().ok_or_else(|| ReportError::Io {
        op: "write",
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "path has no file name"),
    })?;
    create_parent(path)?;
    // Only a regular file (or nothing) is replaced: never a symbolic link
    // (the rename would replace the link, not write through it, but the
    // user meant its target), a device or a folder.
    super::files::check_replaceable(path)?;
    let dir = parent_dir(path);
    // tempfile creates the file with O_EXCL (never through a link), under a
    // name remove_stale_temp_files knows; persist renames it onto `path`.
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(
            ".{}.tmp.{}.",
            file_name.to_string_lossy(),
            std::process::id()
        ))
        .rand_bytes(8)
        .tempfile_in(dir)
        .map_err(io_err("create", path))?;
    {
        let mut out = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut out)?;
        out.flush().map_err(io_err("write", path))?;
    }
    tmp.as_file().sync_all().map_err(io_err("fsync", path))?;
    tmp.persist(path)
        .map_err(|e| io_err("rename temporary file onto", path)(e.error))?;
    sync_dir(dir);
    Ok(())
}

/// Writes `value` as pretty-printed JSON (with a final newline) atomically.
///
/// # Errors
/// [`ReportError::Json`] if `value` cannot be serialised (e.g. a map with
/// non-string keys), [`ReportError::Io`] as [`write_atomic`]. Note that
/// serde_json writes non-finite `f64` as `null`.
pub fn write_json_atomic<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    value: &T,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    write_atomic_with(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(|source| {
            if source.is_io() {
                io_err("write", path)(source.into())
            } else {
                ReportError::Json {
                    path: path.to_path_buf(),
                    source,
                }
            }
        })?;
        w.write_all(b"\n").map_err(io_err("write", path))
    })
}

/// Serialises `rows` to CSV (header from the serde field names of the first
/// row), streamed into the file written atomically ([`write_atomic_with`]).
/// An empty slice gives an empty file (there is no row to take a header
/// from).
///
/// Non-finite floats are written as `NaN`, `inf`, `-inf` (they parse back).
///
/// # Errors
/// [`ReportError::Csv`] if a row cannot be serialised as a flat record (nested
/// structs, maps), [`ReportError::Io`] as [`write_atomic`].
pub fn write_csv_atomic<T: Serialize>(
    path: impl AsRef<Path>,
    rows: &[T],
) -> Result<(), ReportError> {
    let path = path.as_ref();
    // A failed write is the file's (`Io`); a row that is not a record, the
    // CSV's.
    let csv_err = |source: csv::Error| {
        if source.is_io_error() {
            io_err("write", path)(source.into())
        } else {
            ReportError::Csv {
                path: path.to_path_buf(),
                source,
            }
        }
    };
    write_atomic_with(path, |out| {
        let mut w = csv::Writer::from_writer(out);
        for row in rows {
            w.serialize(row).map_err(csv_err)?;
        }
        w.flush().map_err(io_err("write", path))
    })
}

/// [`write_csv_atomic`] with the header written even when `rows` is empty,
/// taken from `template` (whose values are not written): an empty shard's
/// CSV still says what its columns are.
///
/// # Errors
/// As [`write_csv_atomic`].
pub fn write_csv_atomic_with_header<T: Serialize>(
    path: impl AsRef<Path>,
    rows: &[T],
    template: &T,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    if !rows.is_empty() {
        return write_csv_atomic(path, rows);
    }
    let header = header_of(path, template)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_byte_record(&header)
        .map_err(|source| ReportError::Csv {
            path: path.to_path_buf(),
            source,
        })?;
    let bytes = w.into_inner().map_err(|e| ReportError::Csv {
        path: path.to_path_buf(),
        source: csv::Error::from(e.into_error()),
    })?;
    write_atomic(path, &bytes)
}

/// Whether `name` is a temporary name of this module: `.<name>.tmp.<pid>.<n>`.
fn is_temp_name(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    let mut parts = rest.rsplitn(3, '.');
    let (Some(n), Some(pid), Some(stem)) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    // `<n>`: a counter, or tempfile's random letters and digits.
    let alnum = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric());
    alnum(n) && digits(pid) && stem.ends_with(".tmp") && stem.len() > ".tmp".len()
}

/// Removes the temporary files and folders (`.<name>.tmp.<pid>.<n>`) that a
/// killed writer left in `dir` (not below it), and returns them. Only for a
/// folder no other process writes to at the time (a campaign folder under
/// its lock): a live writer's temporary file would be removed too.
///
/// # Errors
/// [`ReportError::Io`] naming the folder or the file that could not be
/// removed. A missing `dir` is not an error.
pub fn remove_stale_temp_files(dir: impl AsRef<Path>) -> Result<Vec<PathBuf>, ReportError> {
    let dir = dir.as_ref();
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_err("list", dir)(e)),
    };
    let mut removed = Vec::new();
    for entry in entries {
        let entry = entry.map_err(io_err("list", dir))?;
        let name = entry.file_name();
        if !name.to_str().is_some_and(is_temp_name) {
            continue;
        }
        let path = entry.path();
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
        let result = if is_dir {
            fs::remove_dir_all(&path)
        } else {
            fs::remove_file(&path)
        };
        match result {
            Ok(()) => removed.push(path),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_err("remove the stale temporary file", &path)(e)),
        }
    }
    Ok(removed)
}

/// A temporary name in `dir` for `name` (see the module docs).
fn temp_name(dir: &Path, name: &str, kind: &str) -> PathBuf {
    dir.join(format!(
        ".{name}.{kind}tmp.{}.{}",
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Files written together into one folder, all or none: each is written
/// (by any writer of this module, or a plot) into a private staging folder
/// inside the target folder, and [`commit`](Self::commit) moves them all
/// into place. A failure while writing (a plot that cannot be drawn) leaves
/// the folder untouched; a failure while moving puts the previous files
/// back. Dropping an uncommitted set removes its staging folder.
///
/// Between the moves of a commit a reader can see some new files beside
/// some old ones for the time of a few renames; a crash in that instant
/// leaves the previous files as `.<name>.old.tmp.<pid>.<n>`.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let mut set = imcpitch::report::FileSet::new(dir.path()).unwrap();
/// imcpitch::report::write_atomic(set.path("a.csv"), b"t\n1\n").unwrap();
/// imcpitch::report::write_atomic(set.path("a.json"), b"{}").unwrap();
/// set.commit().unwrap();
/// assert_eq!(std::fs::read(dir.path().join("a.json")).unwrap(), b"{}");
/// ```
#[derive(Debug)]
pub struct FileSet {
    dir: PathBuf,
    staging: PathBuf,
    names: Vec<String>,
}

impl FileSet {
    /// A new, empty set for `dir` (created if missing).
    ///
    /// # Errors
    /// [`ReportError::Io`] naming the folder.
    pub fn new(dir: impl AsRef<Path>) -> Result<Self, ReportError> {
        let dir = dir.as_ref().to_path_buf();
        fs::create_dir_all(&dir).map_err(io_err("create output directory", &dir))?;
        let staging = temp_name(&dir, "set", "");
        fs::create_dir(&staging).map_err(io_err("create staging directory", &staging))?;
        Ok(Self {
            dir,
            staging,
            names: Vec::new(),
        })
    }

    /// Where to write the file `name` of the set (a path in the staging
    /// folder); `name` is a plain file name.
    pub fn path(&mut self, name: &str) -> PathBuf {
        if !self.names.iter().any(|n| n == name) {
            self.names.push(name.to_string());
        }
        self.staging.join(name)
    }

    /// Moves every file of the set into the folder, replacing the previous
    /// ones, or none of them.
    ///
    /// # Errors
    /// [`ReportError::Io`] naming the file: one that was not written, a
    /// target that is a directory, or a failed move (the previous files
    /// are then restored).
    pub fn commit(self) -> Result<(), ReportError> {
        for name in &self.names {
            let staged = self.staging.join(name);
            let target = self.dir.join(name);
            if !staged.is_file() {
                return Err(io_err("commit the file set with", &staged)(
                    std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "this file of the set was not written",
                    ),
                ));
            }
            // Only a regular file is replaced (not a directory, a symbolic
            // link, a device).
            super::files::check_replaceable(&target)?;
        }
        // (target, backup of the previous file)
        let mut moved: Vec<(PathBuf, Option<PathBuf>)> = Vec::new();
        let mut failure = None;
        for name in &self.names {
            let target = self.dir.join(name);
            let backup = if target.exists() {
                let b = temp_name(&self.dir, name, "old.");
                if let Err(e) = fs::rename(&target, &b) {
                    failure = Some(io_err("move aside", &target)(e));
                    break;
                }
                Some(b)
            } else {
                None
            };
            if let Err(e) = fs::rename(self.staging.join(name), &target) {
                if let Some(b) = &backup {
                    let _ = fs::rename(b, &target);
                }
                failure = Some(io_err("rename temporary file onto", &target)(e));
                break;
            }
            moved.push((target, backup));
        }
        if let Some(e) = failure {
            for (target, backup) in moved.into_iter().rev() {
                match backup {
                    Some(b) => {
                        let _ = fs::rename(&b, &target);
                    }
                    None => {
                        let _ = fs::remove_file(&target);
                    }
                }
            }
            return Err(e);
        }
        for (_, backup) in moved {
            if let Some(b) = backup {
                let _ = fs::remove_file(b);
            }
        }
        sync_dir(&self.dir);
        Ok(())
    }
}

impl Drop for FileSet {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.staging);
    }
}

/// Crash-safe CSV appender: one serde row at a time, each flushed to the
/// operating system before [`append`](Self::append) returns, so a killed
/// process loses at most the row being written (and never leaves a row that
/// looks complete but is not).
///
/// Durability against power loss needs [`sync`](Self::sync) (fsync), which
/// costs milliseconds; call it every few rows or at the end.
///
/// After a crash the file may end in a *torn* row (no terminating newline, or
/// fewer fields than the header). [`open_resume`](Self::open_resume) detects
/// it, truncates the file after the last complete row and returns the
/// complete rows, so a resumed campaign neither loses nor duplicates rows.
pub struct CsvAppender {
    path: PathBuf,
    writer: csv::Writer<File>,
    rows: usize,
    /// Header of a resumed file, compared with the first appended row's.
    check_header: Option<csv::ByteRecord>,
}

impl std::fmt::Debug for CsvAppender {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvAppender")
            .field("path", &self.path)
            .field("rows", &self.rows)
            .finish()
    }
}

impl CsvAppender {
    /// Creates (or truncates) `path` for a fresh run; the header is written
    /// with the first row. Missing parent directories are created.
    ///
    /// # Errors
    /// [`ReportError::Io`] naming `path`.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, ReportError> {
        let path = path.as_ref();
        create_parent(path)?;
        super::files::check_replaceable(path)?;
        let file =
            super::files::no_follow(OpenOptions::new().write(true).create(true).truncate(true))
                .open(path)
                .map_err(io_err("create", path))?;
        sync_dir(parent_dir(path));
        Ok(Self::from_file(path, file, true, 0))
    }

    /// Opens `path` to continue an interrupted run and returns the complete
    /// rows already in it. A missing or empty file behaves as [`create`](Self::create).
    ///
    /// A torn final row is removed by truncating the file after the last
    /// complete row. Torn means: no terminating newline (the commit rule), or
    /// cut at a newline inside a quoted field (odd number of `"` in the row).
    /// A torn header empties the file. The first row appended afterwards is
    /// checked against the file's header.
    ///
    /// # Errors
    /// [`ReportError::Resume`] if a *complete* row is malformed (wrong number
    /// of fields, does not parse as `T`): corruption or a file of another
    /// format, never silently dropped. [`ReportError::Io`] naming `path`.
    pub fn open_resume<T: DeserializeOwned>(
        path: impl AsRef<Path>,
    ) -> Result<(Self, Vec<T>), ReportError> {
        let path = path.as_ref();
        let mut bytes = Vec::new();
        super::files::check_replaceable(path)?;
        match super::files::no_follow(OpenOptions::new().read(true)).open(path) {
            Ok(mut f) => {
                f.read_to_end(&mut bytes).map_err(io_err("read", path))?;
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok((Self::create(path)?, Vec::new()));
            }
            Err(e) => return Err(io_err("open", path)(e)),
        }
        // Only bytes up to the last newline can hold committed rows.
        let committed = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let (rows, keep, header) = parse_committed::<T>(path, &bytes[..committed])?;
        let mut file = super::files::no_follow(OpenOptions::new().read(true).write(true))
            .open(path)
            .map_err(io_err("open for append", path))?;
        if keep as usize != bytes.len() {
            file.set_len(keep).map_err(io_err("truncate", path))?;
            file.sync_all().map_err(io_err("fsync", path))?;
        }
        file.seek(SeekFrom::End(0))
            .map_err(io_err("seek to end of", path))?;
        let needs_header = keep == 0;
        let n = rows.len();
        let mut app = Self::from_file(path, file, needs_header, n);
        if !needs_header {
            app.check_header = header;
        }
        Ok((app, rows))
    }

    fn from_file(path: &Path, file: File, write_header: bool, rows: usize) -> Self {
        let writer = csv::WriterBuilder::new()
            .has_headers(write_header)
            .from_writer(file);
        Self {
            path: path.to_path_buf(),
            writer,
            rows,
            check_header: None,
        }
    }

    /// Appends one row (plus the header if the file is new) and flushes it.
    ///
    /// # Errors
    /// [`ReportError::Csv`] (row not a flat record, or write failure) naming
    /// the file; [`ReportError::HeaderMismatch`] if this is the first row
    /// appended to a resumed file and its columns differ from the file's
    /// header (the file is left unchanged).
    pub fn append<T: Serialize>(&mut self, row: &T) -> Result<(), ReportError> {
        if let Some(found) = &self.check_header {
            let expected = header_of(&self.path, row)?;
            if &expected != found {
                let show = |r: &csv::ByteRecord| {
                    r.iter()
                        .map(String::from_utf8_lossy)
                        .collect::<Vec<_>>()
                        .join(",")
                };
                return Err(ReportError::HeaderMismatch {
                    path: self.path.clone(),
                    found: show(found),
                    expected: show(&expected),
                });
            }
            self.check_header = None;
        }
        self.writer
            .serialize(row)
            .map_err(|source| ReportError::Csv {
                path: self.path.clone(),
                source,
            })?;
        self.writer.flush().map_err(io_err("flush", &self.path))?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes and fsyncs the file (durable against power loss).
    ///
    /// # Errors
    /// [`ReportError::Io`] naming the file.
    pub fn sync(&mut self) -> Result<(), ReportError> {
        self.writer.flush().map_err(io_err("flush", &self.path))?;
        self.writer
            .get_ref()
            .sync_data()
            .map_err(io_err("fsync", &self.path))
    }

    /// Number of complete data rows in the file (resumed plus appended).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The CSV header serde produces for `row`.
fn header_of<T: Serialize>(path: &Path, row: &T) -> Result<csv::ByteRecord, ReportError> {
    let csv_err = |source| ReportError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(row).map_err(csv_err)?;
    let bytes = w
        .into_inner()
        .map_err(|e| csv_err(csv::Error::from(e.into_error())))?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(bytes.as_slice());
    Ok(rdr.byte_headers().map_err(csv_err)?.clone())
}

/// Parses the committed part of a CSV file (it ends in a newline). Returns
/// the complete rows, the byte length to keep (after the last good row) and
/// the header.
///
/// The only torn row that can end in a newline is one cut inside a quoted
/// field that itself contains a newline (e.g. a multi-line error message):
/// its quote count is odd. Any other malformed row is corruption and an
/// error, never silently dropped.
fn parse_committed<T: DeserializeOwned>(
    path: &Path,
    bytes: &[u8],
) -> Result<(Vec<T>, u64, Option<csv::ByteRecord>), ReportError> {
    if bytes.is_empty() {
        return Ok((Vec::new(), 0, None));
    }
    let resume_err = |row: usize, message: String| ReportError::Resume {
        path: path.to_path_buf(),
        row,
        message,
    };
    let odd_quotes = |raw: &[u8]| raw.iter().filter(|&&b| b == b'"').count() % 2 == 1;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(bytes);
    let headers = rdr
        .byte_headers()
        .map_err(|e| resume_err(0, format!("header: {e}")))?
        .clone();
    let mut keep = rdr.position().byte();
    let mut rows = Vec::new();
    let mut record = csv::ByteRecord::new();
    loop {
        let start = rdr.position().byte() as usize;
        let row = rows.len() + 1;
        match rdr.read_byte_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {
                let end = rdr.position().byte();
                let raw = &bytes[start..(end as usize).min(bytes.len())];
                if end as usize >= bytes.len() && odd_quotes(raw) {
                    break; // torn inside a quoted field: dropped
                }
                if record.len() != headers.len() {
                    return Err(resume_err(
                        row,
                        format!(
                            "{} fields where the header has {}",
                            record.len(),
                            headers.len()
                        ),
                    ));
                }
                let v = record
                    .deserialize::<T>(Some(&headers))
                    .map_err(|e| resume_err(row, e.to_string()))?;
                rows.push(v);
                keep = end;
            }
            Err(e) => {
                if odd_quotes(&bytes[start.min(bytes.len())..]) {
                    break;
                }
                return Err(resume_err(row, e.to_string()));
            }
        }
    }
    Ok((rows, keep, Some(headers)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    struct Row {
        id: u32,
        x: f64,
        name: String,
    }

    #[test]
    fn csv_roundtrips_non_finite() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let rows = vec![
            Row {
                id: 1,
                x: f64::NAN,
                name: "a".into(),
            },
            Row {
                id: 2,
                x: f64::INFINITY,
                name: "b, \"q\"".into(),
            },
        ];
        write_csv_atomic(&p, &rows).unwrap();
        let (_, back): (_, Vec<Row>) = CsvAppender::open_resume(&p).unwrap();
        assert!(back[0].x.is_nan());
        assert_eq!(back[1], rows[1]);
    }

    #[test]
    fn torn_header_empties_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        fs::write(&p, b"id,x,na").unwrap();
        let (mut app, rows): (_, Vec<Row>) = CsvAppender::open_resume(&p).unwrap();
        assert!(rows.is_empty());
        app.append(&Row {
            id: 1,
            x: 0.5,
            name: "n".into(),
        })
        .unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "id,x,name\n1,0.5,n\n");
    }

    #[test]
    fn temp_names_are_recognised_and_stale_ones_removed() {
        assert!(is_temp_name(".runs.csv.tmp.123.4"));
        assert!(is_temp_name(".summary.md.old.tmp.9.0"));
        assert!(is_temp_name(".set.tmp.77.1"));
        for keep in [
            "runs.csv",
            ".tmp.1.2",
            ".a.tmp.x.2",
            ".a.tmp.1.",
            "a.tmp.1.2",
            ".a.tmp.1",
        ] {
            assert!(!is_temp_name(keep), "{keep}");
        }
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join(".runs.csv.tmp.4242.0"), b"half").unwrap();
        fs::create_dir(dir.path().join(".set.tmp.4242.1")).unwrap();
        fs::write(dir.path().join(".set.tmp.4242.1/x.svg"), b"<svg").unwrap();
        fs::write(dir.path().join("runs.csv"), b"keep").unwrap();
        let removed = remove_stale_temp_files(dir.path()).unwrap();
        assert_eq!(removed.len(), 2, "{removed:?}");
        let left: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, vec![std::ffi::OsString::from("runs.csv")]);
    }

    #[test]
    fn empty_rows_still_get_a_header() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("e.csv");
        let template = Row {
            id: 0,
            x: 0.0,
            name: String::new(),
        };
        write_csv_atomic_with_header(&p, &[] as &[Row], &template).unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "id,x,name\n");
    }

    /// A set whose second file fails to be written leaves the previous set
    /// untouched and no staging folder behind.
    #[test]
    fn file_set_is_all_or_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let mut set = FileSet::new(d).unwrap();
        write_atomic(set.path("a.csv"), b"old csv").unwrap();
        write_atomic(set.path("a.json"), b"old json").unwrap();
        set.commit().unwrap();

        let mut set = FileSet::new(d).unwrap();
        write_atomic(set.path("a.csv"), b"new csv").unwrap();
        let _ = set.path("a.json"); // the writer fails: never written
        let e = set.commit().unwrap_err();
        assert!(e.to_string().contains("a.json"), "{e}");
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"old csv");
        assert_eq!(fs::read(d.join("a.json")).unwrap(), b"old json");

        // A directory in the way of one file: refused before any move.
        fs::remove_file(d.join("a.json")).unwrap();
        fs::create_dir(d.join("a.json")).unwrap();
        let mut set = FileSet::new(d).unwrap();
        write_atomic(set.path("a.csv"), b"new csv").unwrap();
        write_atomic(set.path("a.json"), b"new json").unwrap();
        assert!(set.commit().is_err());
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"old csv");
        fs::remove_dir(d.join("a.json")).unwrap();
        let mut names: Vec<_> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(names, vec!["a.csv".to_string()], "no staging left");
    }

    #[test]
    fn corrupt_middle_row_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.csv");
        fs::write(&p, b"id,x,name\n1,0.5,a\nzz,0.5,b\n3,0.5,c\n").unwrap();
        let err = CsvAppender::open_resume::<Row>(&p).unwrap_err();
        assert!(matches!(err, ReportError::Resume { row: 2, .. }), "{err}");
    }
}
