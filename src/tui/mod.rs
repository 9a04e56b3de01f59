//! The interactive terminal view (filled in by the TUI work).

use crate::cli::args::RenderArgs;
use crate::cli::CliResult;

pub fn run_interactive(_preset: Option<&str>, _theme: Option<&str>, _mouse: bool) -> CliResult<()> {
    Err("the interactive view is not built yet".into())
}

pub fn render_command(_args: &RenderArgs) -> CliResult<()> {
    Err("render is not built yet".into())
}
