//! Output directories that never hold half-written files.
//!
//! Every file is written to `NAME.partial` and renamed into place by [`OutputDir::commit`];
//! dropping an uncommitted `OutputDir` removes the partial files (and the directory, if this
//! run created it and left it empty).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

pub struct OutputDir {
    dir: PathBuf,
    created: bool,
    pending: Vec<(PathBuf, PathBuf)>,
    committed: bool,
}

fn io_err(path: &Path, e: std::io::Error) -> crate::CliError {
    crate::CliError::io(path, e)
}

impl OutputDir {
    pub fn create(dir: &Path) -> Result<Self, crate::CliError> {
        let created = !dir.exists();
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        Ok(OutputDir {
            dir: dir.to_path_buf(),
            created,
            pending: Vec::new(),
            committed: false,
        })
    }

    /// Opens `name` for writing (as `name.partial` until commit).
    pub fn file(&mut self, name: &str) -> Result<BufWriter<File>, crate::CliError> {
        let final_path = self.dir.join(name);
        let partial = self.dir.join(format!(".{name}.partial"));
        let f = File::create(&partial).map_err(|e| io_err(&partial, e))?;
        self.pending.push((partial, final_path));
        Ok(BufWriter::with_capacity(1 << 16, f))
    }

    /// Writes a whole file.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), crate::CliError> {
        use std::io::Write;
        let mut f = self.file(name)?;
        f.write_all(bytes)
            .map_err(|e| io_err(&self.dir.join(name), e))?;
        f.flush().map_err(|e| io_err(&self.dir.join(name), e))
    }

    /// Renames every partial file into place.
    pub fn commit(mut self) -> Result<(), crate::CliError> {
        for (partial, final_path) in &self.pending {
            std::fs::rename(partial, final_path).map_err(|e| io_err(final_path, e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for (partial, _) in &self.pending {
            let _ = std::fs::remove_file(partial);
        }
        if self.created {
            let _ = std::fs::remove_dir(&self.dir);
        }
    }
}

/// A progress bar on stderr drawn with `template` — hidden with `quiet` or when stderr is not a
/// terminal (the sweep's and the map's).
pub(crate) fn progress_bar(quiet: bool, template: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    let bar = indicatif::ProgressBar::hidden();
    if !quiet && std::io::stderr().is_terminal() {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(indicatif::ProgressStyle::with_template(template).expect("valid template"));
    }
    bar
}
