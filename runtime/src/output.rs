//! Outputs written all or nothing, the one place files are written: a run writes its files into
//! a staging directory beside their destination and moves them in only when it commits, after
//! everything succeeded. A failed run (an error, a panic) drops the staging directory, so the
//! destination is left exactly as it was: no new, replaced or half-written files, no
//! temporaries. A destination that exists and is not a regular file (a directory where a file
//! belongs, a symbolic link, a FIFO, a device, a socket) is refused and left alone, never
//! replaced.

use std::ffi::OsString;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// The files of one run on their way into a directory: each is written into the staging
/// directory under the name it will have, and [`commit`](Self::commit) moves them all in.
/// Dropped without a commit, it removes the staging directory and everything in it.
#[derive(Debug)]
pub struct Staging {
    /// The destination directory, as given; created (with its missing parents) by the commit.
    dir: PathBuf,
    /// The staging directory: beside `dir` when it exists (in its parent, or inside it when
    /// the parent cannot take it), else in its nearest existing ancestor, so that every move
    /// is a rename within one file system.
    staging: PathBuf,
    /// The staged file names, in the order first asked for.
    names: Mutex<Vec<OsString>>,
}

impl Staging {
    /// Stages files for the directory `dir`, which may not exist yet (it is created by the
    /// commit, not before). Fails when `dir` or one of its ancestors exists and is not a
    /// directory, or when no staging directory can be created.
    pub fn new(dir: &Path) -> Result<Self> {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        fn io_error<'a>(
            action: &'static str,
            path: &'a Path,
        ) -> impl FnOnce(io::Error) -> Error + 'a {
            move |source| Error::Io {
                action,
                path: path.to_path_buf(),
                source,
            }
        }
        // The nearest ancestor of `dir` (itself included) that exists.
        let existing = dir
            .ancestors()
            .map(|a| {
                if a.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    a
                }
            })
            .find(|a| fs::symlink_metadata(a).is_ok())
            .unwrap_or(Path::new("."));
        if !fs::metadata(existing).is_ok_and(|m| m.is_dir()) {
            return Err(Error::NotADirectory {
                path: existing.to_path_buf(),
            });
        }
        let existing = fs::canonicalize(existing).map_err(io_error("resolve", existing))?;
        let label = dir.file_name().map_or_else(
            || "output".to_owned(),
            |n| n.to_string_lossy().chars().take(64).collect(),
        );
        static STAGINGS: AtomicUsize = AtomicUsize::new(0);
        let name = format!(
            ".{label}.{}-{}.partial",
            std::process::id(),
            STAGINGS.fetch_add(1, Ordering::Relaxed)
        );
        // Beside an existing `dir`, in its parent, when the parent takes it; else inside
        // `dir` (or the ancestor), where the commit's renames stay on one file system too.
        let beside = fs::symlink_metadata(dir)
            .is_ok()
            .then(|| existing.parent().map(|p| p.join(&name)))
            .flatten();
        let staging = match beside {
            Some(path) if fs::create_dir(&path).is_ok() => path,
            _ => {
                let path = existing.join(&name);
                fs::create_dir(&path).map_err(io_error("create the staging folder", &path))?;
                path
            }
        };
        if let Some(folder) = staging.parent() {
            remove_abandoned(folder, &label);
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            names: Mutex::new(Vec::new()),
        })
    }

    /// Stages the one file `path` (its folder must exist): the staging and the file's name in
    /// it.
    pub fn for_file(path: &Path) -> Result<(Self, PathBuf)> {
        let name = path.file_name().ok_or_else(|| Error::Io {
            action: "write",
            path: path.to_path_buf(),
            source: io::Error::new(io::ErrorKind::InvalidInput, "the path does not name a file"),
        })?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let folder = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if !folder.is_dir() {
            return Err(Error::Io {
                action: "write",
                path: path.to_path_buf(),
                source: io::Error::new(io::ErrorKind::NotFound, "its folder does not exist"),
            });
        }
        let staging = Self::new(dir)?;
        let staged = staging.path(name)?;
        Ok((staging, staged))
    }

    /// Where to write the file that will be `name` in the destination directory (a plain file
    /// name): its path in the staging directory. Refuses a destination that exists and is not
    /// a regular file.
    pub fn path(&self, name: impl AsRef<std::ffi::OsStr>) -> Result<PathBuf> {
        let name = name.as_ref();
        let plain = Path::new(name).file_name() == Some(name);
        if !plain {
            return Err(Error::Io {
                action: "write",
                path: self.dir.join(name),
                source: io::Error::new(io::ErrorKind::InvalidInput, "not a plain file name"),
            });
        }
        check_destination(&self.dir.join(name))?;
        let mut names = self.names.lock().unwrap_or_else(|e| e.into_inner());
        if !names.iter().any(|n| n == name) {
            names.push(name.to_owned());
        }
        Ok(self.staging.join(name))
    }

    /// Stages `bytes` as the file `name`.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> Result<()> {
        let path = self.path(name)?;
        fs::write(&path, bytes).map_err(|source| Error::Io {
            action: "write",
            path: self.destination(name),
            source,
        })
    }

    /// The path the file `name` will have once committed (for messages and reports).
    pub fn destination(&self, name: impl AsRef<Path>) -> PathBuf {
        self.dir.join(name)
    }

    /// Moves every staged file into the destination directory (created with its missing
    /// parents), each by one rename that replaces a regular file of the same name; returns
    /// their destinations. Every destination is checked again before the first move.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let names = std::mem::take(&mut *self.names.lock().unwrap_or_else(|e| e.into_inner()));
        let mut moves = Vec::with_capacity(names.len());
        for name in &names {
            let staged = self.staging.join(name);
            if fs::symlink_metadata(&staged).is_ok() {
                let destination = self.dir.join(name);
                check_destination(&destination)?;
                moves.push((staged, destination));
            }
        }
        if !moves.is_empty() {
            fs::create_dir_all(&self.dir).map_err(|source| Error::Io {
                action: "create",
                path: self.dir.clone(),
                source,
            })?;
        }
        for (staged, destination) in &moves {
            fs::rename(staged, destination).map_err(|source| Error::Io {
                action: "move into place",
                path: destination.clone(),
                source,
            })?;
        }
        Ok(moves.into_iter().map(|(_, d)| d).collect())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        // Best effort: what is left is a hidden folder beside the destination, not in it.
        let _ = fs::remove_dir_all(&self.staging);
    }
}

/// Refuses a `path` that exists and is not a regular file (a symbolic link is refused even
/// when it points at one: replacing it would not write where it points).
pub fn check_destination(path: &Path) -> Result<()> {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_file() => Ok(()),
        Ok(meta) => Err(Error::NotAFile {
            path: path.to_path_buf(),
            kind: kind(&meta.file_type()),
        }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(Error::Io {
            action: "inspect",
            path: path.to_path_buf(),
            source,
        }),
    }
}

/// What a file that is not a regular file is, in words.
fn kind(file_type: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a directory"
    } else if file_type.is_symlink() {
        "a symbolic link"
    } else {
        "not a regular file"
    }
}

/// Writes the one file `path` all or nothing through [`Staging::for_file`]: `write` writes it
/// at the staged path it is given.
pub fn write_file(path: &Path, write: impl FnOnce(&Path) -> io::Result<()>) -> Result<()> {
    let (staging, staged) = Staging::for_file(path)?;
    write(&staged).map_err(|source| Error::Io {
        action: "write",
        path: path.to_path_buf(),
        source,
    })?;
    staging.commit().map(|_| ())
}

/// Removes from `folder` the staging folders for `label` of runs that ended without removing
/// theirs (a process killed or interrupted: a drop never ran), named as [`Staging::new`] names
/// them, whose process no longer runs. Best effort, and Linux only, where `/proc` says which
/// processes run; a folder of a live process, or of another label, is left alone.
#[cfg(target_os = "linux")]
fn remove_abandoned(folder: &Path, label: &str) {
    let Ok(entries) = fs::read_dir(folder) else {
        return;
    };
    let prefix = format!(".{label}.");
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(run) = name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|n| n.strip_suffix(".partial"))
        else {
            continue;
        };
        let Some((pid, count)) = run.split_once('-') else {
            continue;
        };
        let named = pid.parse::<u32>().is_ok() && count.parse::<usize>().is_ok();
        let gone = named && !Path::new("/proc").join(pid).exists();
        if gone && entry.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn remove_abandoned(_: &Path, _: &str) {}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("occupant-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn listing(dir: &Path) -> Vec<(OsString, Vec<u8>)> {
        let mut out: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (e.file_name(), fs::read(e.path()).unwrap_or_default())
            })
            .collect();
        out.sort();
        out
    }

    #[test]
    fn nothing_moves_before_the_commit_and_a_drop_leaves_no_trace() {
        let root = scratch("drop");
        let out = root.join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("a.csv"), "old").unwrap();
        let before = (listing(&root), listing(&out));
        {
            let staging = Staging::new(&out).unwrap();
            staging.write("a.csv", "new").unwrap();
            staging.write("b.csv", "new").unwrap();
            assert_eq!(listing(&out), before.1);
        }
        assert_eq!((listing(&root), listing(&out)), before);

        let staging = Staging::new(&out).unwrap();
        staging.write("a.csv", "new").unwrap();
        staging.write("b.csv", "b").unwrap();
        let moved = staging.commit().unwrap();
        assert_eq!(moved, [out.join("a.csv"), out.join("b.csv")]);
        assert_eq!(fs::read_to_string(out.join("a.csv")).unwrap(), "new");
        assert_eq!(listing(&root).len(), 1, "the staging folder is gone");
    }

    /// A staging folder that a killed run left beside the output is removed by the next run
    /// for the same output; one of a live process or of another output is not.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_killed_run_s_staging_is_removed_by_the_next() {
        let root = scratch("abandoned");
        let out = root.join("out");
        fs::create_dir(&out).unwrap();
        let gone = root.join(format!(".out.{}-0.partial", u32::MAX));
        let live = root.join(format!(".out.{}-999.partial", std::process::id()));
        let other = root.join(format!(".other.{}-0.partial", u32::MAX));
        for dir in [&gone, &live, &other] {
            fs::create_dir(dir).unwrap();
            fs::write(dir.join("summary.md"), "half").unwrap();
        }
        let staging = Staging::new(&out).unwrap();
        assert!(!gone.exists());
        assert!(live.join("summary.md").exists() && other.join("summary.md").exists());
        drop(staging);
    }

    #[test]
    fn a_missing_directory_is_created_by_the_commit_only() {
        let root = scratch("missing");
        let out = root.join("a").join("b");
        drop({
            let staging = Staging::new(&out).unwrap();
            staging.write("x.md", "x").unwrap();
            staging
        });
        assert!(listing(&root).is_empty());
        let staging = Staging::new(&out).unwrap();
        staging.write("x.md", "x").unwrap();
        staging.commit().unwrap();
        assert_eq!(fs::read_to_string(out.join("x.md")).unwrap(), "x");
    }

    #[test]
    fn what_is_not_a_regular_file_is_refused_and_left_alone() {
        let root = scratch("refused");
        fs::create_dir(root.join("dir")).unwrap();
        fs::write(root.join("target"), "kept").unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(root.join("target"), root.join("link")).unwrap();
        let staging = Staging::new(&root).unwrap();
        let error = staging.path("dir").unwrap_err();
        assert!(error.to_string().contains("is a directory"), "{error}");
        #[cfg(unix)]
        {
            let error = staging.path("link").unwrap_err();
            assert!(error.to_string().contains("a symbolic link"), "{error}");
        }
        drop(staging);
        assert_eq!(fs::read_to_string(root.join("target")).unwrap(), "kept");
        // A file where the directory belongs.
        let error = Staging::new(&root.join("target").join("out")).unwrap_err();
        assert!(matches!(error, Error::NotADirectory { .. }), "{error}");
    }
}
