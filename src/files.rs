//! The user's files: where presets and themes live, and writing outputs without ever leaving
//! a half-written or replaced file behind.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The temporary files of the outputs being written now, so that a signal that ends the
/// program can remove them ([`remove_temporaries_and_exit`]).
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn forget(live: &mut Vec<PathBuf>, temp: &Path) {
    live.retain(|p| p != temp);
}

/// Removes every live temporary file and ends the program with `code`. The registry stays
/// locked until the end, so no output is moved into place after its temporary file went.
pub fn remove_temporaries_and_exit(code: i32) -> ! {
    let live = live();
    for temp in live.iter() {
        let _ = std::fs::remove_file(temp);
    }
    std::process::exit(code)
}

pub use backlash::preset::user_dir;

/// Writes `contents` to `path`. A regular file (or a new one) is written atomically: a
/// temporary file beside it, then a rename, and the temporary file is removed if anything
/// fails. A symlink's target is replaced the same way (the link kept); a device or a FIFO is
/// written in place.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut out = Destination::create(path)?;
    // The error names the file already.
    out.write_all(contents)?;
    out.commit()
}

/// Removes the temporary files `.NAME.PID.tmp` beside a target that a run of this program
/// left when it was killed (SIGKILL, a power cut): those whose process is gone. Where the
/// system does not say which processes run (no /proc), none is removed.
fn remove_stale_temporaries(parent: &Path, name: &str) {
    let processes = Path::new("/proc");
    if !processes.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file.strip_prefix(&prefix).and_then(|rest| rest.strip_suffix(".tmp")) else { continue };
        if pid.parse::<u32>().is_ok() && !processes.join(pid).exists() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// How a file is written: in place (a device or a FIFO), or replaced atomically at a path (a
/// regular file or a new one; a symlink's final target, so the link is kept).
enum Plan {
    InPlace,
    Atomic(PathBuf),
}

/// Checks that `path` can be written (without writing anything), and how it will be.
pub fn check_target(path: &Path) -> Result<()> {
    plan(path).map(|_| ())
}

/// Links followed at most before a path is refused (a loop).
const MAX_LINKS: u32 = 40;

fn plan(path: &Path) -> Result<Plan> {
    let shown = path.display().to_string();
    if shown.is_empty() {
        anyhow::bail!("cannot write to an empty name: give a file, or - for standard output");
    }
    if shown.ends_with('/') {
        anyhow::bail!("cannot write {shown}: the name ends in `/`, which names a folder, not a file");
    }
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                // The link is kept: what it names (itself a link, or missing) is written.
                let to = std::fs::read_link(&at).with_context(|| format!("cannot read the link {}", at.display()))?;
                at = if to.is_absolute() { to } else { parent_of(&at).join(to) };
                continue;
            }
            Ok(meta) if meta.is_dir() => anyhow::bail!("cannot write {shown}: it is a folder"),
            Ok(meta) if !meta.is_file() => return Ok(Plan::InPlace),
            Ok(meta) if meta.permissions().readonly() => {
                anyhow::bail!("cannot write {shown}: the file is read-only");
            }
            _ => {}
        }
        let parent = parent_of(&at);
        if !parent.is_dir() {
            if parent.exists() {
                anyhow::bail!("cannot write {shown}: {} is not a folder", parent.display());
            }
            // As the shell does: a missing folder is the user's to make.
            anyhow::bail!("cannot write {shown}: there is no folder {} (none is created)", parent.display());
        }
        return Ok(Plan::Atomic(at));
    }
    anyhow::bail!("cannot write {shown}: more than {MAX_LINKS} links in a row (a loop?)")
}

/// The folder a file is in (`.` for a bare name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    }
}

/// True where two paths name one file: the same path once `.` parts and the current folder
/// are taken out, or one file reached by both (a link, `..`).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let absolute = |p: &Path| -> PathBuf {
        let joined =
            if p.is_absolute() { p.to_path_buf() } else { std::env::current_dir().unwrap_or_default().join(p) };
        joined.components().filter(|c| !matches!(c, std::path::Component::CurDir)).collect()
    };
    if absolute(a) == absolute(b) {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

/// Where an output goes: standard output, a file written in place, or a temporary file that
/// becomes the target on `commit` (and is removed when dropped uncommitted).
pub enum Destination {
    /// `closed` once its reader went (a closed pipe, `| head`): the rest is dropped quietly.
    Stdout {
        out: std::io::BufWriter<std::io::Stdout>,
        closed: bool,
    },
    InPlace {
        path: PathBuf,
        file: std::fs::File,
    },
    Atomic {
        path: PathBuf,
        temp: PathBuf,
        file: Option<std::io::BufWriter<std::fs::File>>,
    },
}

impl Destination {
    /// `-` is standard output.
    pub fn open(path: Option<&str>) -> Result<Destination> {
        match path {
            None | Some("-") => Ok(Destination::Stdout {
                out: std::io::BufWriter::with_capacity(1 << 16, std::io::stdout()),
                closed: false,
            }),
            Some(p) => Destination::create(Path::new(p)),
        }
    }

    pub fn create(path: &Path) -> Result<Destination> {
        let shown = path.display().to_string();
        let target = match plan(path)? {
            Plan::InPlace => {
                // A device or a FIFO (a link to one followed): written where it is.
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .truncate(true)
                    .open(path)
                    .with_context(|| format!("cannot open {shown} for writing"))?;
                return Ok(Destination::InPlace { path: path.to_path_buf(), file });
            }
            Plan::Atomic(target) => target,
        };
        let parent = parent_of(&target);
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        remove_stale_temporaries(&parent, &name);
        let temp = parent.join(format!(".{name}.{}.tmp", std::process::id()));
        // Registered before it exists, so a signal in between still removes it.
        live().push(temp.clone());
        let file = match std::fs::File::create(&temp) {
            Ok(file) => file,
            Err(e) => {
                forget(&mut live(), &temp);
                return Err(e)
                    .with_context(|| format!("cannot write {shown}: no new file can be made in {}", parent.display()));
            }
        };
        Ok(Destination::Atomic { path: target, temp, file: Some(std::io::BufWriter::new(file)) })
    }

    /// Standard output was closed by its reader: a streaming command can stop early.
    pub fn closed(&self) -> bool {
        matches!(self, Destination::Stdout { closed: true, .. })
    }

    /// Finishes the output: flushes it, and moves an atomic file into place.
    pub fn commit(mut self) -> Result<()> {
        match &mut self {
            Destination::Stdout { out, closed } => {
                if !*closed {
                    quiet_when_closed(closed, out.flush())?;
                }
                Ok(())
            }
            Destination::InPlace { path, file } => {
                file.flush().with_context(|| format!("cannot write {}", path.display()))
            }
            Destination::Atomic { path, temp, file } => {
                let Some(writer) = file.take() else { return Ok(()) };
                let synced = (|| -> std::io::Result<()> {
                    let inner = writer.into_inner().map_err(|e| e.into_error())?;
                    inner.sync_all()
                })();
                // The rename and the registry change happen together: a signal sees the
                // temporary file either live or already in place.
                let mut live = live();
                let done = synced.and_then(|()| std::fs::rename(&*temp, &*path));
                if done.is_err() {
                    let _ = std::fs::remove_file(&*temp);
                }
                forget(&mut live, temp);
                done.with_context(|| format!("cannot write {}", path.display()))
            }
        }
    }
}

/// A closed pipe (`| head`) ends standard output quietly; any other failure is an error.
fn quiet_when_closed(closed: &mut bool, done: std::io::Result<()>) -> std::io::Result<()> {
    match done {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            *closed = true;
            Ok(())
        }
        Err(e) => Err(std::io::Error::new(e.kind(), format!("cannot write to standard output: {e}"))),
        Ok(()) => Ok(()),
    }
}

/// An io error that says which output it happened to.
fn named(path: &Path, e: std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display()))
}

impl Write for Destination {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            // A closed pipe ends the output quietly.
            Destination::Stdout { out, closed } => {
                if !*closed {
                    quiet_when_closed(closed, out.write_all(buf))?;
                }
                Ok(buf.len())
            }
            Destination::InPlace { path, file } => file.write(buf).map_err(|e| named(path, e)),
            Destination::Atomic { path, file, .. } => {
                file.as_mut().map_or(Ok(buf.len()), |f| f.write(buf)).map_err(|e| named(path, e))
            }
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Destination::Stdout { out, closed } => {
                if !*closed {
                    quiet_when_closed(closed, out.flush())?;
                }
                Ok(())
            }
            Destination::InPlace { path, file } => file.flush().map_err(|e| named(path, e)),
            Destination::Atomic { path, file, .. } => {
                file.as_mut().map_or(Ok(()), |f| f.flush()).map_err(|e| named(path, e))
            }
        }
    }
}

impl Drop for Destination {
    fn drop(&mut self) {
        // Not committed: the temporary file goes, the target is untouched.
        if let Destination::Atomic { temp, file: Some(_), .. } = self {
            let mut live = live();
            let _ = std::fs::remove_file(&*temp);
            forget(&mut live, temp);
        }
    }
}

/// A preset by name, with the user's folder consulted (the command line and the view share it).
pub fn load_preset(name: Option<&str>) -> anyhow::Result<backlash::preset::Preset> {
    use backlash::preset;
    let dir = user_dir("presets");
    let name = name.unwrap_or(preset::DEFAULT_PRESET);
    if let Some(train) = backlash::train::file::find(name, dir.as_deref())? {
        anyhow::bail!(
            "{} is a gear train, not a gear pair's preset (every command that takes a preset solves it, and the view opens it)",
            train.name
        );
    }
    Ok(preset::load(name, dir.as_deref())?)
}
