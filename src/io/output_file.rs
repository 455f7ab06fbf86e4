//! Output files written atomically: the data goes to a fresh temporary file beside the target
//! (created with O_EXCL and a random name by `tempfile`, so a planted file or symlink cannot
//! redirect it) and is renamed over the target only once complete. On any failure the target
//! is left as it was and the temporary file is removed.

use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why an output could not be written.
#[derive(Debug, Error)]
pub enum OutputError {
    /// A file operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The output's path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// The path is a directory.
    #[error("{0}: is a directory; give a file path")]
    IsDirectory(String),
    /// The path is a symlink, device or other non-regular file, which is never replaced.
    #[error("{0}: exists and is not a regular file; refusing to replace it")]
    NotRegular(String),
    /// The path is a read-only file, which is never replaced.
    #[error("{0}: is read-only; refusing to replace it (make it writable, or give another path)")]
    ReadOnly(String),
    /// The program is stopping (a signal): nothing is written after its handler ran.
    #[error("{0}: not written: the program was interrupted")]
    Interrupted(String),
    /// The output's directory does not exist.
    #[error("{path}: the directory {dir} does not exist")]
    NoDirectory {
        /// The output's path.
        path: String,
        /// Its directory.
        dir: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A file being written; [`OutputFile::commit`] puts it in place.
pub struct OutputFile {
    /// Taken by [`OutputFile::commit`].
    tmp: Option<tempfile::NamedTempFile>,
    path: PathBuf,
    registry: &'static Registry,
}

/// The outputs of a process: the temporary files of those being written, those put in place,
/// and whether the process is stopping. One lock covers creating a temporary file and
/// listing it, and renaming one and recording it, so a signal handler's [`Registry::close`]
/// sees every temporary file there is and every file put in place, and after it nothing is
/// created or renamed (issue 32 item 11: a kill between the two steps left `.NAME.tmp`
/// files, and a rename after the handler ran was never reported).
#[derive(Debug, Default)]
pub(crate) struct Registry(std::sync::Mutex<Outputs>);

#[derive(Debug, Default)]
struct Outputs {
    unfinished: Vec<PathBuf>,
    committed: Vec<PathBuf>,
    closed: bool,
}

impl Registry {
    fn lock(&self) -> std::sync::MutexGuard<'_, Outputs> {
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Deletes the temporary files of the outputs still being written, refuses every output
    /// after (created or committed: [`OutputError::Interrupted`]) and returns the files
    /// put in place before.
    pub(crate) fn close(&self) -> Vec<PathBuf> {
        let mut outputs = self.lock();
        outputs.closed = true;
        for path in outputs.unfinished.drain(..) {
            let _ = std::fs::remove_file(path);
        }
        outputs.committed.clone()
    }
}

/// The registry [`OutputFile::create`] uses.
static OUTPUTS: Registry = Registry(std::sync::Mutex::new(Outputs {
    unfinished: Vec::new(),
    committed: Vec::new(),
    closed: false,
}));

/// For a program's Ctrl-C/SIGTERM handler, which ends the process before the files'
/// destructors could run: deletes the temporary files of every output still being written,
/// makes every later [`OutputFile::create`] and [`OutputFile::commit`] fail (nothing is
/// created or put in place after it, on any thread), and returns the outputs put in place
/// before it, in order, for the handler to report.
pub fn remove_unfinished() -> Vec<PathBuf> {
    OUTPUTS.close()
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // Not committed: removed (tempfile's drop) and forgotten under one lock, so a
        // signal handler never sees it forgotten but still there.
        if let Some(tmp) = self.tmp.take() {
            let mut outputs = self.registry.lock();
            outputs.unfinished.retain(|p| p != tmp.path());
            drop(tmp);
        }
    }
}

impl OutputFile {
    /// Checks `path` (its directory exists; it is not a directory or a special file) and
    /// opens the temporary file, so a bad path fails before any work is done.
    pub fn create(path: &Path) -> Result<OutputFile, OutputError> {
        OutputFile::create_in(path, &OUTPUTS)
    }

    pub(crate) fn create_in(
        path: &Path,
        registry: &'static Registry,
    ) -> Result<OutputFile, OutputError> {
        let shown = || path.display().to_string();
        let existing_mode = match std::fs::symlink_metadata(path) {
            Ok(m) if m.is_dir() => return Err(OutputError::IsDirectory(shown())),
            Ok(m) if !m.file_type().is_file() => return Err(OutputError::NotRegular(shown())),
            // A read-only file (0444) is kept as a person marked it: the rename would replace
            // it anyway (the directory's permissions decide), so refuse instead.
            Ok(m) if m.permissions().readonly() => return Err(OutputError::ReadOnly(shown())),
            Ok(m) => Some(m.permissions()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(path)(e)),
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path.file_name().ok_or_else(|| OutputError::Io {
            path: shown(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"),
        })?;
        // The temporary name must fit NAME_MAX (255 bytes) too: keep at most 200 bytes of the
        // target's name in it.
        let mut stem = name.to_string_lossy().into_owned();
        if stem.len() > 200 {
            let mut cut = 200;
            while !stem.is_char_boundary(cut) {
                cut -= 1;
            }
            stem.truncate(cut);
        }
        let prefix = format!(".{stem}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // A new file gets 0666 less the umask, as a plain create would (tempfile's default is
        // 0600); a replaced file keeps its permissions.
        #[cfg(unix)]
        if existing_mode.is_none() {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        // Checked here so the error names the directory, not tempfile's temporary path.
        if !dir.is_dir() {
            return Err(OutputError::NoDirectory {
                path: shown(),
                dir: dir.display().to_string(),
            });
        }
        // Created and listed under one lock: a signal between the two cannot leave it.
        let mut outputs = registry.lock();
        if outputs.closed {
            return Err(OutputError::Interrupted(shown()));
        }
        let tmp = builder
            .tempfile_in(dir)
            .map_err(|e| io(path)(std::io::Error::new(e.kind(), e.kind().to_string())))?;
        outputs.unfinished.push(tmp.path().to_path_buf());
        drop(outputs);
        let out = OutputFile {
            tmp: Some(tmp),
            path: path.to_path_buf(),
            registry,
        };
        if let (Some(p), Some(tmp)) = (existing_mode, &out.tmp) {
            tmp.as_file().set_permissions(p).map_err(io(path))?;
        }
        Ok(out)
    }

    /// The final path (not the temporary file's).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file, for writing.
    pub fn file(&mut self) -> &mut std::fs::File {
        self.tmp.as_mut().expect("not committed").as_file_mut()
    }

    /// Flushes to disk and renames over the target (refused once the process is stopping:
    /// [`remove_unfinished`]).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let path = self.path.clone();
        let mut tmp = self.tmp.take().expect("not committed");
        let tmp_path = tmp.path().to_path_buf();
        let synced = tmp
            .as_file_mut()
            .flush()
            .and_then(|()| tmp.as_file().sync_all())
            .map_err(io(&path));
        // Renamed and recorded under one lock: a signal handler either sees the file in
        // place and reports it, or the rename never happens.
        let mut outputs = self.registry.lock();
        // An unrenamed file is removed (dropped) under the lock too, before it is unlisted.
        let result = match synced {
            Err(e) => {
                drop(tmp);
                Err(e)
            }
            Ok(()) if outputs.closed => {
                drop(tmp);
                Err(OutputError::Interrupted(path.display().to_string()))
            }
            Ok(()) => match tmp.persist(&path) {
                Ok(_) => {
                    outputs.committed.push(path.clone());
                    Ok(())
                }
                Err(e) => {
                    drop(e.file);
                    Err(io(&path)(e.error))
                }
            },
        };
        outputs.unfinished.retain(|p| p != &tmp_path);
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 32 item 11: once a signal handler closed the outputs ([`Registry::close`]), an
    /// output being written is removed and never renamed, none is created, and the files put
    /// in place before are the ones reported; nothing else is left in the directory.
    #[test]
    fn closing_removes_unfinished_and_refuses_later_outputs() {
        let registry: &'static Registry = Box::leak(Box::default());
        let dir = tempfile::tempdir().unwrap();
        let (a, b, c) = (
            dir.path().join("a"),
            dir.path().join("b"),
            dir.path().join("c"),
        );
        std::fs::write(&b, "old b").unwrap();
        let mut fa = OutputFile::create_in(&a, registry).unwrap();
        fa.file().write_all(b"new a").unwrap();
        let mut fb = OutputFile::create_in(&b, registry).unwrap();
        fb.file().write_all(b"new b").unwrap();
        fa.commit().unwrap();
        assert_eq!(registry.close(), vec![a.clone()]);
        let names = || {
            let mut n: Vec<_> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().into_string().unwrap())
                .collect();
            n.sort();
            n
        };
        // b's temporary file went with the handler; its commit is refused, b kept.
        assert_eq!(names(), ["a", "b"]);
        assert!(matches!(fb.commit(), Err(OutputError::Interrupted(_))));
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "old b");
        assert!(matches!(
            OutputFile::create_in(&c, registry),
            Err(OutputError::Interrupted(_))
        ));
        assert_eq!(names(), ["a", "b"]);
        assert_eq!(registry.close(), vec![a]);
    }

    /// Threads writing outputs while the handler closes: after it, every file in the
    /// directory is one it reported (or an old one) and no temporary file is left.
    #[test]
    fn closing_while_threads_write_leaves_only_reported_files() {
        for round in 0..20 {
            let registry: &'static Registry = Box::leak(Box::default());
            let dir = tempfile::tempdir().unwrap();
            let reported = std::thread::scope(|scope| {
                for t in 0..4 {
                    let d = dir.path();
                    scope.spawn(move || {
                        for i in 0..300 {
                            let path = d.join(format!("{t}-{i}"));
                            let Ok(mut f) = OutputFile::create_in(&path, registry) else {
                                break;
                            };
                            let _ = f.file().write_all(b"x");
                            if f.commit().is_err() {
                                break;
                            }
                        }
                    });
                }
                std::thread::sleep(std::time::Duration::from_millis(2 + round));
                registry.close()
            });
            let mut on_disk: Vec<PathBuf> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            on_disk.sort();
            let mut reported = reported;
            reported.sort();
            assert_eq!(on_disk, reported, "round {round}");
        }
    }

    #[test]
    fn writes_atomically_and_refuses_bad_targets() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let mut f = OutputFile::create(&path).unwrap();
        f.file().write_all(b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        // Dropped without commit: target untouched, no temporary file left.
        let mut f = OutputFile::create(&path).unwrap();
        f.file().write_all(b"half").unwrap();
        drop(f);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(matches!(
            OutputFile::create(dir.path()),
            Err(OutputError::IsDirectory(_))
        ));
        assert!(OutputFile::create(&dir.path().join("missing/x.txt")).is_err());
        // A name of 255 bytes (NAME_MAX) works: the temporary name is shortened.
        let long = dir.path().join("n".repeat(251) + ".png");
        let mut f = OutputFile::create(&long).unwrap();
        f.file().write_all(b"x").unwrap();
        f.commit().unwrap();
        std::fs::remove_file(&long).unwrap();
        // A new file gets the permissions a plain create gives here (0666 less the umask).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let plain = dir.path().join("plain");
            std::fs::File::create(&plain).unwrap();
            let new = dir.path().join("new.txt");
            OutputFile::create(&new).unwrap().commit().unwrap();
            let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode(&new), mode(&plain));
            std::fs::remove_file(&plain).unwrap();
            std::fs::remove_file(&new).unwrap();
        }
        // Issue 32 item 17: a read-only target is refused, and left as it was.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let kept = dir.path().join("kept.txt");
            std::fs::write(&kept, "mine").unwrap();
            std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o444)).unwrap();
            assert!(matches!(
                OutputFile::create(&kept),
                Err(OutputError::ReadOnly(_))
            ));
            assert_eq!(std::fs::read_to_string(&kept).unwrap(), "mine");
            std::fs::remove_file(&kept).unwrap();
        }
        #[cfg(unix)]
        {
            let link = dir.path().join("link");
            std::os::unix::fs::symlink(&path, &link).unwrap();
            assert!(matches!(
                OutputFile::create(&link),
                Err(OutputError::NotRegular(_))
            ));
        }
    }
}
