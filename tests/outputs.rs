//! Where the command line's output goes: devices and FIFOs written in place, regular files (a
//! symlink's target too, the link kept) replaced atomically, no temporary file left and no
//! target touched by a signal or a full disk, long outputs
//! streamed in flat memory, and a progress bar only on a terminal.
#![cfg(feature = "cli")]

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_backlash");

fn backlash() -> Command {
    let mut command = Command::new(BIN);
    command.env("XDG_CONFIG_HOME", "/nonexistent-backlash-test");
    command
}

/// A fresh empty folder for one test, removed at the end.
struct Folder(PathBuf);

impl Folder {
    fn new(name: &str) -> Folder {
        let dir = std::env::temp_dir().join(format!("backlash-outputs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Folder(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn entries(&self) -> Vec<String> {
        std::fs::read_dir(&self.0).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn text(path: &Path) -> String {
    path.display().to_string()
}

fn stderr_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The peak resident memory of a running process, in bytes.
fn peak_memory(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse::<u64>().unwrap() * 1024
}

/// Waits until `ready` holds while the program runs, failing the test where it ends first:
/// bounded by the program's own work, never by a clock.
fn wait_for(what: &str, child: &mut Child, mut ready: impl FnMut() -> bool) {
    while !ready() {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("{what}: the program ended first ({status})");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn signal(pid: u32, name: &str) {
    assert!(Command::new("kill").args([&format!("-{name}"), &pid.to_string()]).status().unwrap().success());
}

const LONG_TIME: [&str; 5] = ["time", "--periods", "200000", "--samples-per-period", "64"];

/// A long `time` run writing to `output`, once the temporary file `.NAME.PID.tmp` beside the
/// file it will replace (`name`, in `dir`) holds 1 MB: rows are written as they are computed,
/// so the temporary file grows long before the end.
fn long_run_writing(output: &Path, dir: &Folder, name: &str) -> Child {
    let mut child = backlash()
        .args(LONG_TIME)
        .args(["--output", &text(output)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let temp = dir.path(&format!(".{name}.{}.tmp", child.id()));
    wait_for("1 MB written", &mut child, || std::fs::metadata(&temp).is_ok_and(|m| m.len() > 1 << 20));
    child
}

#[test]
fn a_fifo_is_written_in_place() {
    let dir = Folder::new("fifo");
    let fifo = dir.path("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let (sender, read) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || sender.send(std::fs::read_to_string(fifo).unwrap()));
    }
    let out = backlash().args(["time", "--periods", "2", "--output", &text(&fifo)]).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    // A reader still waiting means the FIFO was never opened for writing.
    let written = read.recv_timeout(Duration::from_secs(10)).expect("nothing was written into the FIFO");
    assert!(written.starts_with("# backlash.time/1\nt,d,v\n0.0,0.0,0.0\n"), "{written}");
    assert_eq!(written.lines().count(), 3 + 2 * 64);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO was replaced");
    assert_eq!(dir.entries(), ["pipe"]);
}

#[test]
#[ignore = "makes a device node in its own folder: needs root (.ci/run runs it as root with --ignored)"]
fn a_character_device_stays_a_device() {
    // A rename over a device would succeed as root: the device must be written, not replaced.
    // A private null device in the test's own folder, never the machine's /dev/null.
    let dir = Folder::new("device");
    let device = dir.path("null");
    make_device(&device, 3);
    let out = backlash().args(["time", "--periods", "2", "--output", &text(&device)]).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(std::fs::symlink_metadata(&device).unwrap().file_type().is_char_device(), "the device was replaced");
    assert_eq!(dir.entries(), ["null"], "a temporary file was left beside the device");
}

/// Issue 30: a symlink's target is replaced atomically like any regular file, so a run
/// interrupted while writing through the link leaves the target as it was (it used to hold
/// the rows written so far), and the link stays a link.
#[test]
fn an_interrupted_write_through_a_symlink_leaves_its_target() {
    let dir = Folder::new("symlink-signal");
    let (target, link) = (dir.path("good.csv"), dir.path("link.csv"));
    std::fs::write(&target, "good\n").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    // The temporary file is the target's, beside it.
    let child = long_run_writing(&link, &dir, "good.csv");
    signal(child.id(), "TERM");
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(143), "{}", stderr_of(&out));
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "good\n");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
    let mut names = dir.entries();
    names.sort();
    assert_eq!(names, ["good.csv", "link.csv"]);
}

#[test]
fn a_symlink_is_kept_and_its_target_replaced() {
    let dir = Folder::new("symlink");
    let (target, link) = (dir.path("target.csv"), dir.path("link.csv"));
    std::fs::write(&target, "old contents that are longer than nothing\n").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let out = backlash().args(["time", "--periods", "1", "--output", &text(&link)]).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
    let written = std::fs::read_to_string(&target).unwrap();
    assert!(written.starts_with("# backlash.time/1\nt,d,v\n") && !written.contains("old"), "{written}");
    let mut names = dir.entries();
    names.sort();
    assert_eq!(names, ["link.csv", "target.csv"]);
}

#[test]
fn a_signal_removes_the_temporary_file() {
    for (name, code) in [("INT", 130), ("TERM", 143)] {
        let dir = Folder::new(&format!("signal-{name}"));
        let file = dir.path("f.csv");
        let child = long_run_writing(&file, &dir, "f.csv");
        let peak = peak_memory(child.id());
        signal(child.id(), name);
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(code), "SIG{name}: {}", stderr_of(&out));
        assert!(stderr_of(&out).contains("interrupted"), "{}", stderr_of(&out));
        assert!(dir.entries().is_empty(), "SIG{name} left {:?}", dir.entries());
        assert!(peak < 64 << 20, "peak memory {peak} bytes while streaming");
    }
}

/// A private character device `1:minor` (3 null, 7 full) at `path`: root only.
fn make_device(path: &Path, minor: u32) {
    let made = Command::new("mknod").args(["-m", "666", &text(path), "c", "1", &minor.to_string()]).status();
    assert!(made.is_ok_and(|s| s.success()), "mknod {} failed: the test needs root", text(path));
}

#[test]
#[ignore = "mounts a 64 KiB tmpfs on its own folder: needs root and changes the machine's mounts; run by hand"]
fn a_full_disk_leaves_no_temporary_file() {
    let dir = Folder::new("full");
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs", &text(&dir.0)])
        .status()
        .is_ok_and(|s| s.success());
    assert!(mounted, "no tmpfs could be mounted: the test needs root");
    struct Unmount<'a>(&'a Path);
    impl Drop for Unmount<'_> {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(self.0).status();
        }
    }
    let _unmount = Unmount(&dir.0);
    let needle = "No space left on device";
    let file = dir.path("f.csv");
    // About 700 kB of rows: more than the 64 KiB the tmpfs holds.
    let out = backlash().args(["time", "--periods", "200", "--output", &text(&file)]).output().unwrap();
    let err = stderr_of(&out);
    assert_ne!(out.status.code(), Some(0));
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(needle) && err.contains("f.csv"), "{err}");
    assert!(dir.entries().is_empty(), "left {:?}", dir.entries());
}

/// Reads at least `bytes` of a running command's standard output, then stops it.
fn head_of_stream(args: &[&str], bytes: usize) -> (Vec<u8>, u64) {
    let mut child = backlash().args(args).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut head = vec![0; bytes];
    // The pipe stays open until the peak is read: closing it would end the command.
    let reading = std::thread::spawn(move || stdout.read_exact(&mut head).map(|()| (head, stdout)));
    wait_for("the output", &mut child, || reading.is_finished());
    let (head, stdout) = reading.join().unwrap().expect("the stream ended early");
    let peak = peak_memory(child.id());
    drop(stdout);
    child.kill().unwrap();
    child.wait().unwrap();
    (head, peak)
}

#[test]
fn time_json_streams_in_flat_memory() {
    // Held whole, this output took 2.39 GB before its first byte.
    let (head, peak) = head_of_stream(&[&LONG_TIME[..], &["--format", "json"]].concat(), 4 << 20);
    let head = String::from_utf8(head).unwrap();
    let start = "{\n  \"format\": \"backlash.time/1\",\n  \"program\": \"backlash ";
    assert!(head.starts_with(start), "{}", &head[..200]);
    assert!(head.contains("\",\n  \"method\": \"exact\",\n  \"omega\": 0.8,\n"), "{}", &head[..200]);
    assert!(head.contains("\"columns\": [\"t\",\"d\",\"v\"],\n  \"rows\": [\n    [0.0, 0.0, 0.0],\n"));
    assert!(peak < 64 << 20, "peak memory {peak} bytes");
}

#[test]
fn sweeps_and_diagrams_stream_in_flat_memory() {
    // Held whole, a sweep took 1.9 KB a point (1.9 GB at the million points allowed) and wrote
    // nothing before its last point; a diagram 16 bytes a sample (160 MB at 10^7).
    let (head, peak) = head_of_stream(&["sweep", "--points", "1000000"], 256 << 10);
    let head = String::from_utf8_lossy(&head);
    let lines: Vec<&str> = head.lines().collect();
    assert_eq!(lines[0], "# backlash.sweep/2");
    assert!(lines[2].starts_with("0.2,up,"), "{}", lines[2]);
    assert!(peak < 64 << 20, "sweep: peak memory {peak} bytes");
    let diagram = ["bifurcation", "--points", "500", "--periods", "10000", "--format", "json"];
    let (head, peak) = head_of_stream(&diagram, 256 << 10);
    let head = String::from_utf8_lossy(&head);
    assert!(head.contains("\"rows\": [\n    [\n      0.2,\n      \"up\",\n"), "{}", &head[..300]);
    assert!(peak < 64 << 20, "bifurcation: peak memory {peak} bytes");
}

#[test]
fn poincare_with_a_huge_count_streams_instead_of_aborting() {
    let (head, peak) = head_of_stream(&["poincare", "--periods", "100000000000", "--transient", "0"], 64 << 10);
    let head = String::from_utf8(head).unwrap();
    let lines: Vec<&str> = head.lines().collect();
    assert_eq!(lines[..2], ["# backlash.poincare/1", "n,d,v"]);
    assert!(lines[2].starts_with("1,") && lines[3].starts_with("2,"), "{head}");
    assert!(peak < 64 << 20, "peak memory {peak} bytes");
    // A closed pipe stops it: `| head` ends the command.
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("'{BIN}' poincare --periods 100000000000 --transient 0 | head -4"))
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 4);
}

#[test]
fn poincare_chunks_continue_without_a_new_transient() {
    // More points than one chunk: the rows past the chunk boundary continue the same orbit.
    let args = ["poincare", "--preset", "table1_b01", "--omega", "0.31", "--periods", "4100", "--transient", "601"];
    let out = backlash().args(args).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let d: Vec<f64> = text.lines().skip(2).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert_eq!(d.len(), 4100);
    // Period 2: every point equals the one two before it, across the boundary at 4096 too.
    assert!(d.windows(3).all(|w| (w[0] - w[2]).abs() < 1e-8), "not period 2 throughout");
    assert!((d[4095] - d[4096]).abs() > 1e-4);
}

#[test]
fn a_progress_bar_only_on_a_terminal() {
    let dir = Folder::new("progress");
    let file = dir.path("b.csv");
    let args = ["bifurcation", "--from", "0.8", "--to", "1.2", "--points", "100", "--periods", "50"];
    let transient = ["--transient", "600"];
    // Not a terminal: nothing extra on stderr.
    let out = backlash().args(args).args(transient).args(["--output", &text(&file)]).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(out.stderr.is_empty(), "{}", stderr_of(&out));
    // A terminal (a pseudo-terminal from `script`): the bar, cleared before the results. The
    // bar appears after its first tenth of a second: a run long enough to draw it (free_play's
    // chaotic columns, which close no cycle to cut the run short).
    let long = ["--preset", "free_play", "--transient", "2000"];
    let shown = format!(
        "XDG_CONFIG_HOME=/nonexistent '{BIN}' {} {} --output '{}'",
        args.join(" "),
        long.join(" "),
        text(&file)
    );
    let typescript = dir.path("typescript");
    // util-linux's `script` is part of every machine this runs on (CI included).
    let out = Command::new("script")
        .args(["-qec", &shown, &text(&typescript)])
        .stdin(Stdio::null())
        .output()
        .expect("`script` (util-linux) gives the command a terminal");
    let screen = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{screen}");
    assert!(screen.contains("bifurcation [") && screen.contains("/200"), "{screen:?}");
    assert!(screen.trim_end().ends_with("\x1b[2K"), "the bar was not cleared: {screen:?}");
    assert_eq!(std::fs::read_to_string(&file).unwrap().lines().count(), 2 + 200 * 50);
}

#[test]
#[ignore = "makes a device node in its own folder: needs root (.ci/run runs it as root with --ignored)"]
fn a_failing_device_or_standard_output_is_one_line() {
    // A private full device in the test's own folder, never the machine's /dev/full.
    let dir = Folder::new("full-device");
    let device = dir.path("full");
    make_device(&device, 7);
    let path = text(&device);
    let full = || std::fs::OpenOptions::new().write(true).open(&device).unwrap();
    let written = format!("cannot write {path}: No space left");
    for (args, needle) in [
        (vec!["time", "--periods", "1", "--output", &path], written.as_str()),
        (vec!["steady", "--output", &path], written.as_str()),
        (vec!["time", "--periods", "1"], "cannot write to standard output: No space left"),
        (vec!["steady"], "cannot write to standard output: No space left"),
    ] {
        let out = backlash().args(&args).stdout(full()).output().unwrap();
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle) && !err.contains("standard output: cannot"), "{args:?}: {err}");
    }
}
