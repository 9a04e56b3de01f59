//! The `backlash` binary: the interactive terminal view and the headless command line.

mod cli;
mod files;
mod map_text;
mod plot;
mod tui;

use clap::Parser;
use cli::args::Cli;
use std::io::{IsTerminal, Write};

/// An error and its causes as one line, each cause once (library messages already carry
/// their io or TOML cause).
pub fn one_line(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let part = cause.to_string();
        if !text.contains(part.trim()) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(part.trim());
        }
    }
    text.replace('\n', " ")
}

/// SIGINT, SIGTERM and SIGHUP remove the temporary files of unfinished outputs and end the
/// program with 128 + the signal's number (130 for SIGINT). Only for the subcommands: the
/// interactive view reads Ctrl-C as a key and restores the terminal itself.
fn remove_temporaries_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    // Without a handler (it could not be installed) a signal ends the program as it would anyway.
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else { return };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            // Over a progress bar: clear its line first.
            let clear = if std::io::stderr().is_terminal() { "\r\x1b[2K" } else { "" };
            // Not eprintln: a closed stderr must not stop the clean-up.
            let _ = writeln!(std::io::stderr(), "{clear}interrupted by signal {signal}");
            files::remove_temporaries_and_exit(128 + signal);
        }
    });
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            // One clear line, not a usage dump.
            let text = e.render().to_string();
            let head: Vec<&str> =
                text.lines().take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:")).map(str::trim).collect();
            eprintln!("{} (see `backlash --help`)", head.join(" "));
            std::process::exit(2);
        }
    };
    let result = match cli.command {
        Some(command) => {
            if !matches!(command, cli::args::Command::MeasureView(_)) {
                remove_temporaries_on_signals();
            }
            cli::run(command)
        }
        None => {
            if std::io::stdout().is_terminal() && std::io::stdin().is_terminal() {
                tui::run_interactive(cli.preset.as_deref(), cli.theme.as_deref(), !cli.no_mouse)
            } else {
                Err(anyhow::anyhow!("the interactive view needs a terminal; for scripts use `backlash render` (one frame as text) or the commands time, steady, sweep, compare, poincare, bifurcation (see `backlash --help`)"))
            }
        }
    };
    if let Err(error) = result {
        eprintln!("error: {}", one_line(&error));
        std::process::exit(1);
    }
}
