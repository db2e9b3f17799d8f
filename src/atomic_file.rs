//! Outputs that are whole or absent: every file the program writes (CSV, JSON, PNG, SVG,
//! REPORT.md, cache entries) is first written to a temporary file in the same folder,
//! flushed to disk and then renamed over its name. A rename within one file system is
//! atomic, so a Ctrl-C, a kill or a crash leaves the previous file or the new one, never a
//! truncated one; at worst a hidden `.tmp-<pid>-<n>-<name>` file is left beside it. Such a
//! leftover is never read as an output ([`is_temporary`]: `tiedarch merge` skips them) and
//! is removed by the next whole write of the same file once its process has gone.

use std::ffi::OsString;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `bytes` to `path` through a temporary file and a rename (module documentation).
pub fn write_atomically(path: &Path, bytes: impl AsRef<[u8]>) -> io::Result<()> {
    write_atomically_with(path, |tmp| fs::write(tmp, bytes.as_ref()))
}

/// Creates `path` through `write`, which writes the whole file at the temporary path it is
/// handed (for writers that take a path, such as plotters' backends); the temporary file is
/// then flushed to disk and renamed to `path`. Where `write`, the flush or the rename fails,
/// the temporary file is removed and `path` is left as it was.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&Path) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = temporary_path(path)?;
    let result = write(&tmp)
        .and_then(|()| fs::File::open(&tmp)?.sync_all())
        .and_then(|()| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result?;
    remove_leftovers(path);
    // The rename itself reaches the disk with the folder's entry (best effort: not every
    // platform can open a folder).
    if let Ok(dir) = fs::File::open(folder(path)) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// Whether `path` names a temporary file of [`write_atomically_with`]
/// (`.tmp-<pid>-<n>-<name>`): a write under way, or one a crash left behind.
pub fn is_temporary(path: &Path) -> bool {
    temporary_parts(path).is_some()
}

/// The process id and target name of a temporary file's name.
fn temporary_parts(path: &Path) -> Option<(u32, String)> {
    let name = path.file_name()?.to_str()?;
    let mut parts = name.strip_prefix(".tmp-")?.splitn(3, '-');
    let pid = parts.next()?.parse().ok()?;
    parts.next()?.parse::<u64>().ok()?;
    Some((pid, parts.next()?.to_string()))
}

/// Removes the temporary files of `path` that processes which have ended left behind (an
/// interrupted write of an earlier run). Best effort, and only where the system lists its
/// processes in `/proc`: a file of a process that may still be writing is left alone.
fn remove_leftovers(path: &Path) {
    let (Some(name), Ok(entries)) = (path.file_name(), fs::read_dir(folder(path))) else {
        return;
    };
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    for entry in entries.flatten() {
        let leftover = entry.path();
        if let Some((pid, target)) = temporary_parts(&leftover)
            && *target == *name
            && pid != std::process::id()
            && !proc.join(pid.to_string()).exists()
        {
            let _ = fs::remove_file(&leftover);
        }
    }
}

/// The folder `path` is in (`.` for a bare file name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A fresh hidden name beside `path` that keeps its extension (plotters picks the image
/// format from it): `.tmp-<pid>-<n>-<name>`.
fn temporary_path(path: &Path) -> io::Result<PathBuf> {
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} does not name a file", path.display()),
        )
    })?;
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let mut tmp_name = OsString::from(format!(".tmp-{}-{n}-", std::process::id()));
    tmp_name.push(name);
    Ok(folder(path).join(tmp_name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("tiedarch-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_write_replaces_the_file_and_leaves_nothing_beside_it() {
        let dir = scratch("replace");
        let path = dir.join("out.csv");
        write_atomically(&path, "old\n").unwrap();
        write_atomically(&path, "new\n").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new\n");
        assert_eq!(entries(&dir), ["out.csv"]);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_writer_that_fails_half_way_leaves_the_old_file() {
        let dir = scratch("fails");
        let path = dir.join("fig.png");
        write_atomically(&path, "old").unwrap();
        let e = write_atomically_with(&path, |tmp| {
            // The temporary name keeps the extension (plotters picks the format from it).
            assert_eq!(tmp.extension().unwrap(), "png");
            fs::write(tmp, "half of a ne")?;
            Err(io::Error::other("the writer stopped"))
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "the writer stopped");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(entries(&dir), ["fig.png"]);
        let _ = fs::remove_dir_all(&dir);
    }

    /// Issue 14: a write killed before its rename left `.tmp-<pid>-<n>-<name>` beside the
    /// file for good (and `tiedarch merge` read such a leftover as a shard). The next whole
    /// write of the file removes the leftovers of processes that have ended; another
    /// file's temporary files and a live process's stay.
    #[test]
    fn issue14_a_killed_write_left_its_temporary_file_for_good() {
        let dir = scratch("leftover");
        let path = dir.join("rows.json");
        // No process has this id (above Linux's largest, 2^22).
        let dead = dir.join(".tmp-4294967295-0-rows.json");
        let live = dir.join(format!(".tmp-{}-999999-rows.json", std::process::id()));
        let other = dir.join(".tmp-4294967295-0-other.json");
        for p in [&dead, &live, &other] {
            fs::write(p, "{\"half").unwrap();
        }
        assert!(is_temporary(&dead) && is_temporary(&live) && !is_temporary(&path));
        assert!(!is_temporary(Path::new(".tmp-x-0-rows.json")));
        write_atomically(&path, "{}").unwrap();
        let mut expected = vec![
            format!(".tmp-{}-999999-rows.json", std::process::id()),
            ".tmp-4294967295-0-other.json".to_string(),
            "rows.json".to_string(),
        ];
        if !Path::new("/proc/self").exists() {
            expected.push(".tmp-4294967295-0-rows.json".to_string());
        }
        expected.sort();
        assert_eq!(entries(&dir), expected);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_folder_in_the_way_is_an_error_and_the_folder_stays() {
        let dir = scratch("folder");
        let path = dir.join("taken");
        fs::create_dir(&path).unwrap();
        assert!(write_atomically(&path, "x").is_err());
        assert!(path.is_dir());
        assert_eq!(entries(&dir), ["taken"]);
        assert!(write_atomically(Path::new("/"), "x").is_err());
        let _ = fs::remove_dir_all(&dir);
    }
}
