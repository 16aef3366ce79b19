//! One writer per output folder: an advisory lock on `campaign.lock`.
//!
//! A campaign (or a merge) holds an exclusive advisory lock
//! ([`std::fs::File::try_lock`], `flock(2)` on Unix, `LockFileEx` on
//! Windows) on `<folder>/campaign.lock` from before it reads or writes the
//! folder until it returns. The operating system releases the lock when the
//! file is closed, so it is released on any exit, a `SIGKILL` included; a
//! second writer (a Slurm requeue while the old task still runs, a replaced
//! Kubernetes pod on a shared volume, a user starting twice) is refused with
//! the holder's record: process id, host, program and start time.
//!
//! The file is never deleted (deleting a lock file lets two processes lock
//! two different files of one name); a clean release empties it. A holder
//! record found by the process that gets the lock is therefore *stale*: its
//! writer died without releasing (the kernel dropped its lock), and the new
//! holder reports it ([`FolderLock::stale`]).
//!
//! On NFS, Linux emulates `flock` with byte-range locks through the lock
//! manager (`lockd`); a file system without locking makes the lock fail
//! with [`CampaignError::Lock`] rather than run unprotected.

use std::fs::{File, OpenOptions, TryLockError};

/// The most of a lock file's holder record read (a record is some 200
/// bytes; a planted huge file is read no further).
const MAX_RECORD_BYTES: u64 = 64 << 10;

/// How long a held lock with an empty holder record is tried again before
/// it is refused (see [`FolderLock::acquire`]).
const EMPTY_RECORD_WAIT: std::time::Duration = std::time::Duration::from_secs(2);
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CampaignError;

pub use super::files::LOCK_FILE;

/// Who holds (or held) a folder's lock.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct LockHolder {
    /// Process id.
    pub pid: u32,
    /// Host name (`unknown` where it cannot be read).
    pub host: String,
    /// Program and version, e.g. `imcpitch 0.1.0`.
    pub program: String,
    /// What it is doing (`campaign`, `merge`).
    pub command: String,
    /// When it took the lock (seconds since the Unix epoch).
    pub started_unix_s: u64,
}

impl LockHolder {
    fn this_process(command: &str) -> Self {
        Self {
            pid: std::process::id(),
            host: host_name(),
            program: format!("imcpitch {}", env!("CARGO_PKG_VERSION")),
            command: command.to_string(),
            started_unix_s: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
        }
    }
}

impl std::fmt::Display for LockHolder {
    /// `pid 1234 on host node7 (imcpitch 0.1.0 campaign, since unix time 1767225600)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "pid {} on host {} ({} {}, since unix time {})",
            self.pid, self.host, self.program, self.command, self.started_unix_s
        )
    }
}

/// The host name: the kernel's (Linux), else `$HOSTNAME`, else `unknown`.
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "unknown".to_string())
}

/// The holder record in a lock file's text, for messages: the parsed record,
/// or the raw text when it cannot be parsed (a writer killed while writing
/// it), or `None` for an empty file.
fn describe(text: &str) -> Option<String> {
    let text = text.trim();
    if text.is_empty() {
        return None;
    }
    Some(match serde_json::from_str::<LockHolder>(text) {
        Ok(h) => h.to_string(),
        Err(_) => format!("an unreadable holder record {text:?}"),
    })
}

/// The exclusive lock on an output folder, held until dropped (see the
/// module docs).
#[derive(Debug)]
pub struct FolderLock {
    file: File,
    path: PathBuf,
    stale: Option<String>,
}

impl FolderLock {
    /// Takes the lock of `dir` (which must exist) for `command`, or refuses.
    ///
    /// # Errors
    /// [`CampaignError::Locked`] naming the holder when another process (or
    /// another open of the file in this process) holds it;
    /// [`CampaignError::Lock`] when the lock file cannot be created, read,
    /// written or locked (a file system without locks).
    pub fn acquire(dir: &Path, command: &str) -> Result<Self, CampaignError> {
        let path = dir.join(LOCK_FILE);
        let fail = |what: &str, e: std::io::Error| CampaignError::Lock {
            path: path.clone(),
            message: format!("{what}: {e}"),
        };
        // Never through a symbolic link (a link planted at the lock's name
        // would have the lock write its holder record anywhere).
        let mut file = crate::report::no_follow(
            OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false),
        )
        .open(&path)
        .map_err(|e| fail("cannot open (a symbolic link is refused)", e))?;
        // An empty record under a held lock is transient: a holder that has
        // not written its record yet, or a lock released (record emptied,
        // file closed) whose open file is still shared by a child process
        // forked in this process and not yet exec'd (a lock of this kind
        // belongs to the open file, which `fork` shares). Such a lock is
        // tried again for up to EMPTY_RECORD_WAIT before it is refused.
        let waited_from = std::time::Instant::now();
        loop {
            match file.try_lock() {
                Ok(()) => break,
                Err(TryLockError::WouldBlock) => {
                    // Best effort: where locks are mandatory (Windows) the
                    // holder's record cannot be read.
                    let mut text = String::new();
                    let _ = file.seek(SeekFrom::Start(0));
                    let _ = (&file).take(MAX_RECORD_BYTES).read_to_string(&mut text);
                    if let Some(holder) = describe(&text) {
                        return Err(CampaignError::Locked { path, holder });
                    }
                    if waited_from.elapsed() >= EMPTY_RECORD_WAIT {
                        return Err(CampaignError::Locked {
                            path,
                            holder: "another process (its record is not readable yet)".into(),
                        });
                    }
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                Err(TryLockError::Error(e)) => return Err(fail("cannot lock", e)),
            }
        }
        let _ = file.seek(SeekFrom::Start(0));
        let mut text = String::new();
        (&file)
            .take(MAX_RECORD_BYTES)
            .read_to_string(&mut text)
            .map_err(|e| fail("cannot read", e))?;
        let stale = describe(&text);
        let mut record = serde_json::to_vec(&LockHolder::this_process(command))
            .map_err(|e| fail("cannot encode the holder record", e.into()))?;
        record.push(b'\n');
        file.set_len(0)
            .and_then(|()| file.seek(SeekFrom::Start(0)).map(|_| ()))
            .and_then(|()| file.write_all(&record))
            .and_then(|()| file.sync_data())
            .map_err(|e| fail("cannot write the holder record", e))?;
        Ok(Self { file, path, stale })
    }

    /// The record of a previous holder that died without releasing the lock
    /// (found when this lock was taken), if any.
    pub fn stale(&self) -> Option<&str> {
        self.stale.as_deref()
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for FolderLock {
    /// Empties the holder record (a clean release), then closing the file
    /// releases the lock.
    fn drop(&mut self) {
        let _ = self.file.set_len(0);
        let _ = self.file.sync_data();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_lock_is_refused_naming_the_holder_and_released_on_drop() {
        let dir = tempfile::tempdir().unwrap();
        let first = FolderLock::acquire(dir.path(), "campaign").unwrap();
        assert_eq!(first.stale(), None);
        match FolderLock::acquire(dir.path(), "campaign") {
            Err(CampaignError::Locked { holder, .. }) => {
                assert!(
                    holder.contains(&format!("pid {}", std::process::id())),
                    "{holder}"
                );
            }
            other => panic!("expected Locked, got {other:?}"),
        }
        drop(first);
        assert_eq!(
            std::fs::read(dir.path().join(LOCK_FILE)).unwrap(),
            b"",
            "a clean release empties the record"
        );
        let again = FolderLock::acquire(dir.path(), "merge").unwrap();
        assert_eq!(again.stale(), None);
    }

    #[test]
    fn a_record_left_by_a_dead_holder_is_reported_as_stale() {
        let dir = tempfile::tempdir().unwrap();
        let dead = LockHolder {
            pid: 4_000_000,
            host: "node7".into(),
            program: "imcpitch 0.0.1".into(),
            command: "campaign".into(),
            started_unix_s: 17,
        };
        std::fs::write(
            dir.path().join(LOCK_FILE),
            serde_json::to_vec(&dead).unwrap(),
        )
        .unwrap();
        let lock = FolderLock::acquire(dir.path(), "campaign").unwrap();
        let stale = lock.stale().unwrap();
        assert!(stale.contains("pid 4000000 on host node7"), "{stale}");
        // The file now holds this process's record.
        let now: LockHolder = serde_json::from_slice(&std::fs::read(lock.path()).unwrap()).unwrap();
        assert_eq!(now.pid, std::process::id());
        assert_eq!(now.command, "campaign");
    }
}
