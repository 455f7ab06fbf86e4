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
}

/// Temporary files of live [`OutputFile`]s, for [`remove_unfinished`].
static UNFINISHED: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

fn unfinished() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED.lock().unwrap_or_else(|e| e.into_inner())
}

/// Deletes the temporary files of every output still being written: for a program's
/// Ctrl-C/SIGTERM handler, which ends the process before the files' destructors could run.
pub fn remove_unfinished() {
    for path in unfinished().drain(..) {
        let _ = std::fs::remove_file(path);
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // Not committed: tempfile removes the file; forget it here.
        if let Some(tmp) = &self.tmp {
            let tmp = tmp.path();
            unfinished().retain(|p| p != tmp);
        }
    }
}

impl OutputFile {
    /// Checks `path` (its directory exists; it is not a directory or a special file) and
    /// opens the temporary file, so a bad path fails before any work is done.
    pub fn create(path: &Path) -> Result<OutputFile, OutputError> {
        let shown = || path.display().to_string();
        let existing_mode = match std::fs::symlink_metadata(path) {
            Ok(m) if m.is_dir() => return Err(OutputError::IsDirectory(shown())),
            Ok(m) if !m.file_type().is_file() => return Err(OutputError::NotRegular(shown())),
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
        let tmp = builder
            .tempfile_in(dir)
            .map_err(|e| io(path)(std::io::Error::new(e.kind(), e.kind().to_string())))?;
        if let Some(p) = existing_mode {
            tmp.as_file().set_permissions(p).map_err(io(path))?;
        }
        unfinished().push(tmp.path().to_path_buf());
        Ok(OutputFile {
            tmp: Some(tmp),
            path: path.to_path_buf(),
        })
    }

    /// The final path (not the temporary file's).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file, for writing.
    pub fn file(&mut self) -> &mut std::fs::File {
        self.tmp.as_mut().expect("not committed").as_file_mut()
    }

    /// Flushes to disk and renames over the target.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let path = self.path.clone();
        let mut tmp = self.tmp.take().expect("not committed");
        let tmp_path = tmp.path().to_path_buf();
        let result = tmp
            .as_file_mut()
            .flush()
            .and_then(|()| tmp.as_file().sync_all())
            .map_err(io(&path))
            .and_then(|()| tmp.persist(&path).map(drop).map_err(|e| io(&path)(e.error)));
        // Listed until here, so a signal before the rename removes the file.
        unfinished().retain(|p| p != &tmp_path);
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
