//! What makes a sweep directory survive kills, full disks, damaged files and a second run:
//! the `.lock` file, the checksummed `.progress` log, and the fault-injection checkpoints the
//! reliability tests use.

use crate::tables::io;
use crate::{Error, Result};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// 64-bit FNV-1a of `bytes` (a checksum against damage, not against an adversary).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// One line of `.progress`: after task `task`, the tables had these lengths (bytes), and the
/// bytes the task appended to each had these checksums.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProgressEntry {
    /// The task just written.
    pub task: u64,
    /// Length of each table after it (bytes).
    pub lengths: Vec<u64>,
    /// FNV-1a of the bytes the task appended to each table.
    pub checksums: Vec<u64>,
}

impl ProgressEntry {
    /// The line, with its newline: `task len… sum…` (sums as 16 hex digits).
    pub fn line(&self) -> String {
        let mut s = self.task.to_string();
        for l in &self.lengths {
            s.push_str(&format!(" {l}"));
        }
        for c in &self.checksums {
            s.push_str(&format!(" {c:016x}"));
        }
        s.push('\n');
        s
    }

    /// Parses a complete line (without its newline) of a log over `tables` tables; `None` for
    /// anything torn or malformed.
    fn parse(line: &str, tables: usize) -> Option<ProgressEntry> {
        let parts: Vec<&str> = line.split(' ').collect();
        if parts.len() != 1 + 2 * tables {
            return None;
        }
        let dec = |s: &str| -> Option<u64> {
            (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
                .then(|| s.parse().ok())
                .flatten()
        };
        let task = dec(parts[0])?;
        let lengths = parts[1..=tables]
            .iter()
            .map(|s| dec(s))
            .collect::<Option<Vec<_>>>()?;
        let checksums = parts[1 + tables..]
            .iter()
            .map(|s| {
                (s.len() == 16)
                    .then(|| u64::from_str_radix(s, 16).ok())
                    .flatten()
            })
            .collect::<Option<Vec<_>>>()?;
        Some(ProgressEntry {
            task,
            lengths,
            checksums,
        })
    }
}

/// Where a resumed sweep continues, after checking the partial tables against `.progress`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResumePoint {
    /// Next task to run.
    pub next: u64,
    /// Lengths to truncate the tables to (empty: start them afresh).
    pub lengths: Vec<u64>,
    /// Bytes of `.progress` that hold the verified entries (the rest is cut off).
    pub progress_bytes: u64,
    /// Set when a table disagreed with the log: which one, and from which task it is re-run.
    pub damaged: Option<String>,
}

/// Reads `.progress` and verifies every recorded task's bytes in every table: lengths must
/// grow, fit the file, and the appended bytes must match their checksums. The run continues
/// after the last task that verifies in every table; anything after it (a torn line, a row
/// cut short by a full disk, a changed byte) is dropped and re-run.
pub fn resume_point(
    progress: &Path,
    tables: &[(PathBuf, String)],
    first_task: u64,
) -> Result<ResumePoint> {
    let mut fresh = ResumePoint {
        next: first_task,
        lengths: Vec::new(),
        progress_bytes: 0,
        damaged: None,
    };
    let log = match std::fs::read(progress) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(fresh),
        Err(e) => return Err(io(progress, e)),
    };
    let mut contents = Vec::with_capacity(tables.len());
    for (path, header) in tables {
        let mut bytes = Vec::new();
        match std::fs::File::open(path) {
            Ok(mut f) => {
                f.read_to_end(&mut bytes).map_err(|e| io(path, e))?;
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(path, e)),
        }
        if !bytes.starts_with(header.as_bytes()) {
            if !log.is_empty() && log.contains(&b'\n') {
                fresh.damaged = Some(format!(
                    "{}: the header is missing or damaged; re-running every task",
                    path.display()
                ));
            }
            return Ok(fresh);
        }
        contents.push(bytes);
    }
    let mut at = ResumePoint {
        lengths: tables.iter().map(|(_, h)| h.len() as u64).collect(),
        ..fresh.clone()
    };
    let mut offset = 0usize;
    for (expected_task, raw) in (first_task..).zip(log.split_inclusive(|b| *b == b'\n')) {
        if !raw.ends_with(b"\n") {
            break; // torn last line: that task was never recorded
        }
        let line = std::str::from_utf8(&raw[..raw.len() - 1]).unwrap_or("");
        let entry = match ProgressEntry::parse(line, tables.len()) {
            Some(e) if e.task == expected_task => e,
            _ => {
                at.damaged = Some(format!(
                    "{}: an entry is unreadable; re-running from task {expected_task}",
                    progress.display()
                ));
                break;
            }
        };
        let bad = (0..tables.len()).find(|&k| {
            let (from, to) = (at.lengths[k], entry.lengths[k]);
            to < from
                || to > contents[k].len() as u64
                || fnv1a64(&contents[k][from as usize..to as usize]) != entry.checksums[k]
        });
        if let Some(k) = bad {
            at.damaged = Some(format!(
                "{}: the rows of task {} are truncated or changed; re-running from task {}",
                tables[k].0.display(),
                entry.task,
                entry.task
            ));
            break;
        }
        offset += raw.len();
        at.lengths = entry.lengths;
        at.next = entry.task + 1;
        at.progress_bytes = offset as u64;
    }
    if at.next == first_task {
        at.lengths.clear();
    }
    Ok(at)
}

/// An exclusive claim on a sweep directory: `.lock` holds the owner's pid, host and process
/// start time. Removed when dropped; left behind by a killed process, where the next run
/// recognises it as stale (same host, and that pid is gone or is another process).
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
}

/// This machine's name (for lock files).
pub fn host_name() -> String {
    for p in ["/proc/sys/kernel/hostname", "/etc/hostname"] {
        if let Ok(s) = std::fs::read_to_string(p) {
            let s = s.trim();
            if !s.is_empty() {
                return s.to_string();
            }
        }
    }
    std::env::var("HOSTNAME").unwrap_or_else(|_| "unknown-host".into())
}

/// Start time of process `pid` in clock ticks since boot (Linux `/proc/PID/stat` field 22);
/// `None` where there is no such process (or no `/proc`).
fn process_start(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the command name (field 2) is parenthesised and may hold spaces: split after it
    let rest = &stat[stat.rfind(')')? + 2..];
    rest.split(' ').nth(19)?.parse().ok()
}

impl DirLock {
    /// Claims `dir` (which must exist). Refuses while another live process holds it; takes
    /// over a stale lock and returns its description as the second value.
    pub fn acquire(dir: &Path) -> Result<(DirLock, Option<String>)> {
        let path = dir.join(".lock");
        let pid = std::process::id();
        let host = host_name();
        let mine = format!(
            "pid {pid} host {host} start {}\n",
            process_start(pid).unwrap_or(0)
        );
        let mut stale = None;
        for _ in 0..3 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    f.write_all(mine.as_bytes()).map_err(|e| io(&path, e))?;
                    return Ok((DirLock { path }, stale));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    let field = |k: &str| -> Option<&str> {
                        let mut w = text.split_whitespace();
                        while let Some(x) = w.next() {
                            if x == k {
                                return w.next();
                            }
                        }
                        None
                    };
                    let holder_pid: Option<u32> = field("pid").and_then(|p| p.parse().ok());
                    let holder_host = field("host").unwrap_or("?").to_string();
                    let holder_start: Option<u64> = field("start").and_then(|s| s.parse().ok());
                    let is_stale = holder_host == host
                        && match holder_pid {
                            // half-written by a process killed while creating it
                            None => true,
                            Some(p) => match process_start(p) {
                                None => std::path::Path::new("/proc/self").exists(),
                                Some(s) => holder_start.is_some_and(|h| h != 0 && h != s),
                            },
                        };
                    if !is_stale {
                        return Err(Error::invalid(
                            "--out",
                            dir.display(),
                            format!(
                                "another sweep is running in it (lock {} held by pid {} on host {holder_host}); wait for it to end, or delete the lock if that process is gone",
                                path.display(),
                                holder_pid.map(|p| p.to_string()).unwrap_or_else(|| "?".into()),
                            ),
                        ));
                    }
                    stale = Some(format!(
                        "took over the stale lock of pid {} on {holder_host} (that process is gone)",
                        holder_pid
                            .map(|p| p.to_string())
                            .unwrap_or_else(|| "?".into())
                    ));
                    match std::fs::remove_file(&path) {
                        Ok(()) => {}
                        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                        Err(e) => return Err(io(&path, e)),
                    }
                }
                Err(e) => return Err(io(&path, e)),
            }
        }
        Err(Error::invalid(
            "--out",
            dir.display(),
            "the lock file keeps changing: another sweep is starting in it",
        ))
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Fault injection for the reliability tests: with `ROTORBEAR_FAULT_KILL_AT=N` in the
/// environment, the process sends itself SIGKILL at its N-th durable step (each table append,
/// `.progress` entry, Parquet conversion and rename), so a test can kill a sweep at a chosen,
/// reproducible moment. Without the variable this is one relaxed atomic increment.
pub(crate) fn checkpoint() {
    static COUNT: AtomicU64 = AtomicU64::new(0);
    static KILL_AT: std::sync::OnceLock<Option<u64>> = std::sync::OnceLock::new();
    let at = *KILL_AT.get_or_init(|| {
        std::env::var("ROTORBEAR_FAULT_KILL_AT")
            .ok()
            .and_then(|v| v.parse().ok())
    });
    let n = COUNT.fetch_add(1, Ordering::Relaxed) + 1;
    if at == Some(n) {
        let _ = std::process::Command::new("sh")
            .arg("-c")
            .arg(format!("kill -KILL {}", std::process::id()))
            .status();
        // SIGKILL is delivered asynchronously; never continue past the chosen moment
        std::process::abort();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // from the FNV reference test suite (Fowler, Noll, Vo)
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn progress_lines_round_trip_and_torn_ones_are_refused() {
        let e = ProgressEntry {
            task: 7,
            lengths: vec![10, 20],
            checksums: vec![1, u64::MAX],
        };
        let line = e.line();
        assert_eq!(ProgressEntry::parse(line.trim_end(), 2), Some(e));
        for cut in 1..line.len() - 1 {
            let torn = &line[..cut];
            if let Some(p) = ProgressEntry::parse(torn, 2) {
                panic!("torn line {torn:?} parsed as {p:?}");
            }
        }
    }
}
