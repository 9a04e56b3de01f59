//! The command-line grammar.

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand, ValueEnum};

/// The registered methods, for `--method`'s parser and help.
fn method_names() -> PossibleValuesParser {
    PossibleValuesParser::new(backlash::METHODS.iter().map(|m| m.name))
}

#[derive(Parser, Debug)]
#[command(name = "backlash", version, about = "Gear rattle: the non-linear torsional vibration of a gear pair with backlash", long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Open the interactive view without mouse capture.
    #[arg(long)]
    pub no_mouse: bool,
    /// Theme of the interactive view (name or TOML file).
    #[arg(long)]
    pub theme: Option<String>,
    /// Preset the interactive view opens on.
    #[arg(long)]
    pub preset: Option<String>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// The trajectory (t, d, v) from an initial state.
    Time(TimeArgs),
    /// The steady state at one frequency.
    Steady(SteadyArgs),
    /// The spectrum of the steady state (frequency, amplitude, phase), as the paper's Figs. 7 and 13.
    Spectrum(SpectrumArgs),
    /// A frequency response: steady states swept up, down or both.
    Sweep(SweepArgs),
    /// Every method side by side at one frequency, each against the exact method.
    Compare(CompareArgs),
    /// The Poincare section (the state once an excitation period) after the transient.
    Poincare(PoincareArgs),
    /// The bifurcation diagram: Poincare samples of the steady motion at each frequency.
    Bifurcation(BifurcationArgs),
    /// A parameter map: the steady state over a grid of two parameters, one sweep along x per
    /// y value; rows in parallel, or a shard of them (--shard K/N) for a cluster.
    Map(MapArgs),
    /// Follows one periodic orbit of the exact flow in one parameter, through folds onto its
    /// unstable parts, with every fold, period doubling and grazing located on its own
    /// condition.
    Branch(BranchArgs),
    /// Continues one event (fold, period_doubling, grazing_drive, grazing_back,
    /// stage_boundary) in two parameters: the curves where it happens, such as the rattle
    /// thresholds.
    Boundary(BoundaryArgs),
    /// Joins the shards of a map into the file one run would have written, refusing shards of
    /// different maps and naming missing rows.
    Merge(MergeArgs),
    /// The paper's figures (and a regime map) as SVG or PNG files, with an index.md.
    Figures(FiguresArgs),
    /// The presets, one line each.
    Presets(ListArgs),
    /// The methods and their settings (`--opt KEY=VALUE`).
    Methods(ListArgs),
    /// A gear train preset: `train show PRESET` prints its assembled matrices (every command
    /// that takes a preset solves trains).
    Train(TrainArgs),
    /// Print one frame of the interactive view as text.
    Render(RenderArgs),
    /// Times the interactive view's own work (for `cargo bench --bench tui`).
    #[command(hide = true)]
    MeasureView(MeasureArgs),
}

pub use crate::tui::measure::Measured;

#[derive(Args, Debug)]
pub struct MeasureArgs {
    #[arg(value_enum)]
    pub what: Measured,
    /// How many times; the total time in nanoseconds is printed.
    #[arg(long, default_value_t = 100)]
    pub iterations: u64,
}

#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// A built-in preset name, a preset in the user folder, or a TOML file.
    #[arg(long)]
    pub preset: Option<String>,
    /// Set a parameter: inertia (I), stiffness (K), damping (C), stiffness_ratio (alpha),
    /// half_backlash (b), drive_clearance (b+), back_clearance (b-), mean_force (Fm),
    /// amplitude (Fp, first harmonic), omega (w), mesh_order (z), contact_ratio (eps),
    /// mesh_stiffness_ratio (r). I, K, w, r from 1e-30 to 1e30; C, alpha (and stage
    /// stiffnesses) from 0 to 1e30; b, b+, b- (and stage breakpoints) from 0 to 1e100; Fm, Fp
    /// (and phases, transmission-error amplitudes) from -1e100 to 1e100; the displacement
    /// scale they make from 1e-100 to 1e100.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// An excitation harmonic Fp_j sin(j w t + phi_j), PHASE in radians and optional (0 where
    /// left out: `1:0.03`); repeatable, replaces the preset's list.
    #[arg(long = "harmonic", value_name = "J:AMP[:PHASE]", allow_hyphen_values = true)]
    pub harmonic: Vec<String>,
    /// A further contact stage: beyond |d - e| = AT on SIDE (drive or back), fs has slope
    /// STIFFNESS (relative to K); all three are needed (no stiffness goes without saying);
    /// repeatable, replaces the preset's stages.
    #[arg(long = "stage", value_name = "SIDE:AT:STIFFNESS", allow_hyphen_values = true)]
    pub stage: Vec<String>,
    /// A term of the mesh stiffness k(t) = 1 + sum kappa_n cos(n z w t + phi_n), PHASE optional
    /// (0 where left out); repeatable, replaces the preset's mesh stiffness.
    #[arg(long = "mesh-harmonic", value_name = "N:AMP[:PHASE]", allow_hyphen_values = true)]
    pub mesh_harmonic: Vec<String>,
    /// A term of the static transmission error e(t) = sum e_n cos(n z w t + psi_n) (units of
    /// d), PHASE optional (0 where left out); repeatable, replaces the preset's.
    #[arg(long = "te-harmonic", value_name = "N:AMP[:PHASE]", allow_hyphen_values = true)]
    pub te_harmonic: Vec<String>,
    /// The excitation frequency w (short for --set omega=W).
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// For a gear train: the clearance (from 1) whose u the scalar fields (amplitude, max,
    /// min, mean) measure; 1 where not given.
    #[arg(long, value_name = "J")]
    pub clearance: Option<usize>,
}

impl ModelArgs {
    /// No preset named and nothing set.
    pub fn empty() -> ModelArgs {
        ModelArgs {
            preset: None,
            set: Vec::new(),
            harmonic: Vec::new(),
            stage: Vec::new(),
            mesh_harmonic: Vec::new(),
            te_harmonic: Vec::new(),
            omega: None,
            clearance: None,
        }
    }
}

/// `train`: what a gear train preset assembles.
#[derive(Args, Debug)]
pub struct TrainArgs {
    #[command(subcommand)]
    pub action: TrainAction,
}

#[derive(clap::Subcommand, Debug)]
pub enum TrainAction {
    /// The coordinates, the kinematic matrix B (built trains), M, C, K, the forces and the
    /// clearances the preset assembles.
    Show(TrainShowArgs),
}

#[derive(Args, Debug)]
pub struct TrainShowArgs {
    /// The train preset: a built-in name, a preset in the user folder, or a TOML file.
    pub preset: String,
    /// Set a train's scalar first (`mass.1.2`, `clearance.1.drive_clearance`,
    /// `gear.idler.inertia`, ...).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Args, Debug, Clone)]
pub struct MethodArgs {
    /// The solution method.
    #[arg(long, default_value = "exact", value_parser = method_names())]
    pub method: String,
    /// A setting of the chosen method (see `backlash methods`).
    #[arg(long = "opt", value_name = "KEY=VALUE")]
    pub opt: Vec<String>,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    Json,
    /// Aligned columns for reading (`compare`); elsewhere the same as csv.
    Table,
}

/// Which sweeps to run.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DirectionArg {
    Up,
    Down,
    Both,
}

impl From<DirectionArg> for backlash::response::Directions {
    fn from(d: DirectionArg) -> Self {
        match d {
            DirectionArg::Up => Self::Up,
            DirectionArg::Down => Self::Down,
            DirectionArg::Both => Self::Both,
        }
    }
}

/// Where results go.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Write to this file instead of standard output (`-`): a regular file (a symlink's
    /// target too, the link kept) is replaced atomically, a device or FIFO is written in
    /// place. Its folder must exist: as in the shell, none is created (a missing one is
    /// refused, before any work).
    #[arg(long, value_name = "FILE")]
    pub output: Option<String>,
}

/// A figure of the results.
#[derive(Args, Debug, Clone)]
pub struct PlotArgs {
    /// Draw a figure to FILE.svg or FILE.png (written atomically); the data is then written
    /// only where --output says.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<String>,
    /// The figure's size in pixels (100 to 10000 each way).
    #[arg(long, value_name = "WxH", default_value = "1000x700")]
    pub plot_size: String,
}

/// Along x, each row's sweep direction.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowDirection {
    Up,
    Down,
}

#[derive(Args, Debug)]
pub struct MapArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    /// The x axis: a --set key (omega, mean_force, damping, ...; a train's keys, as
    /// mesh.2.half_backlash), the range and the points (1 to 1000000), e.g. omega=0.2:2:200.
    /// Each row is a sweep along x. Default: omega over the preset's sweep range and points.
    #[arg(long, value_name = "KEY=FROM:TO:POINTS", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// The y axis, one row per value, e.g. mean_force=0:0.05:100.
    #[arg(long, value_name = "KEY=FROM:TO:POINTS", allow_hyphen_values = true)]
    pub y: String,
    /// The direction of each row's sweep along x.
    #[arg(long, value_enum, default_value = "up")]
    pub direction: RowDirection,
    /// The columns, comma-separated, of amplitude, max, min, mean, rms, h1, h2, h3, period,
    /// stable, stability, lyapunov, impacts_drive, impacts_back, clearance_fraction,
    /// impact_velocity_max, regime (default amplitude,period,regime); a train's are period,
    /// stable, stability, lyapunov and per clearance J uJ_amplitude, uJ_max, uJ_min, uJ_mean,
    /// uJ_impacts_drive, uJ_impacts_back, uJ_clearance_fraction, uJ_impact_velocity_max,
    /// uJ_regime (default every uJ_amplitude, period, every uJ_regime).
    #[arg(long, value_name = "M1,M2,...")]
    pub measure: Option<String>,
    /// The state d,v at t = 0 each row starts from (rest by default); a train's 2n numbers
    /// q1..qn, v1..vn.
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Only shard K of N (1 <= K <= N): rows K-1, K-1+N, ... (for a cluster; `merge` joins them).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The measure the figure colours beside the regime map (default amplitude).
    #[arg(long, value_name = "MEASURE")]
    pub plot_measure: Option<String>,
    /// Check the arguments and print the map's size and the shard's rows, computing nothing
    /// (as a cluster script does before it queues the shards).
    #[arg(long)]
    pub check: bool,
    /// csv (with its `#` header; shards are always csv) or json (table is csv here).
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard files written by `map --shard K/N`, in any order.
    #[arg(required = true, value_name = "SHARD")]
    pub shards: Vec<String>,
    /// The measure the figure colours beside the regime map (default amplitude).
    #[arg(long, value_name = "MEASURE")]
    pub plot_measure: Option<String>,
    /// csv (the file one run writes) or json (table is csv here).
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

pub use crate::plot::paper::FiguresArgs;

#[derive(Args, Debug)]
pub struct TimeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Initial state d,v at t = 0 (rest by default), each from -1e100 to 1e100.
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// End time (> 0).
    #[arg(long, conflicts_with = "periods", allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// End time in excitation periods (> 0; default 20). Rows are written as they are computed.
    #[arg(long, allow_hyphen_values = true)]
    pub periods: Option<f64>,
    /// Samples per excitation period when --at is not given (2 to 100000).
    #[arg(long, default_value_t = 64, allow_hyphen_values = true)]
    pub samples_per_period: usize,
    /// Exactly these times (each >= 0) instead of even samples.
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', allow_hyphen_values = true)]
    pub at: Vec<f64>,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct SteadyArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Start from a grid of initial states and report every attractor reached.
    #[arg(long)]
    pub all: bool,
    /// Starts per axis for --all (2 to 64; grid x grid starts).
    #[arg(long, default_value_t = 12, allow_hyphen_values = true)]
    pub grid: usize,
    #[arg(long, value_enum, default_value = "json")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Args, Debug)]
pub struct SpectrumArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Highest frequency printed, in multiples of w (a positive finite number).
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub up_to: f64,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    /// The first frequency of the range (the preset's sweep range where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// The last frequency of the range (the preset's where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Frequencies in the range (1 to 1000000; the preset's where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub points: Option<usize>,
    #[arg(long, value_enum, default_value = "both")]
    pub direction: DirectionArg,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct BranchArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The parameter and its range, KEY=FROM:TO (any --set key; omega over the preset's sweep
    /// range by default). The branch starts at FROM from the steady state the initial state
    /// reaches there.
    #[arg(long, value_name = "KEY=FROM:TO", allow_hyphen_values = true)]
    pub param: Option<String>,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Branch points at most (2 to 1000000).
    #[arg(long, default_value_t = 20_000, allow_hyphen_values = true)]
    pub max_points: usize,
    /// A continuation knob: step, step_min, step_max (dimensionless arc lengths),
    /// follow_doubling (on, off: follow the orbit of twice the period from each period
    /// doubling), samples, tolerance, iterations, max_turn, newton_step, on_hyperplane.
    #[arg(long = "opt", value_name = "KEY=VALUE")]
    pub opt: Vec<String>,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct BoundaryArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The event: fold, period_doubling, grazing_drive, grazing_back, stage_boundary; on a gear
    /// train fold, period_doubling, neimark_sacker, grazing_drive:J, grazing_back:J.
    #[arg(long)]
    pub event: String,
    /// The window's first parameter, KEY=FROM:TO.
    #[arg(long, value_name = "KEY=FROM:TO", allow_hyphen_values = true)]
    pub x: String,
    /// The window's second parameter, KEY=FROM:TO.
    #[arg(long, value_name = "KEY=FROM:TO", allow_hyphen_values = true)]
    pub y: String,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Points per curve at most (2 to 1000000).
    #[arg(long, default_value_t = 2000, allow_hyphen_values = true)]
    pub points: usize,
    /// A step knob, as for `branch`.
    #[arg(long = "opt", value_name = "KEY=VALUE")]
    pub opt: Vec<String>,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Compare over a range from this frequency (with --to or --points; a missing end, or both,
    /// from the preset's sweep range): every method's frequency response against the exact
    /// one's, as missed, extra and non_orbits.
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// The last frequency of the range.
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Frequencies in the range (1 to 1000000; the preset's where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub points: Option<usize>,
    #[arg(long, value_enum, default_value = "both")]
    pub direction: DirectionArg,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct PoincareArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The solver: the exact one only (the Poincare map is the exact flow's; it has no
    /// settings).
    #[arg(long, default_value = "exact", value_parser = ["exact"])]
    pub method: String,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Poincare points to print after the transient (at least 1; written as they are computed,
    /// so any count runs in flat memory).
    #[arg(long, default_value_t = 200, allow_hyphen_values = true)]
    pub periods: usize,
    /// Periods skipped as transient.
    #[arg(long, default_value_t = 500, allow_hyphen_values = true)]
    pub transient: usize,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct BifurcationArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The first frequency of the range (the preset's sweep range where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// The last frequency of the range (the preset's where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Frequencies in the range (1 to 1000000; the preset's where not given).
    #[arg(long, allow_hyphen_values = true)]
    pub points: Option<usize>,
    /// Poincare samples per frequency (at least 1; points x periods x directions at most 10^7).
    #[arg(long, default_value_t = 100, allow_hyphen_values = true)]
    pub periods: usize,
    /// Periods skipped as transient at each frequency.
    #[arg(long, default_value_t = 300, allow_hyphen_values = true)]
    pub transient: usize,
    #[arg(long, value_enum, default_value = "both")]
    pub direction: DirectionArg,
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub plot: PlotArgs,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The preset and every model flag the other commands take.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The method and its settings.
    #[command(flatten)]
    pub method: MethodArgs,
    #[arg(long, value_enum, default_value = "main")]
    pub view: crate::tui::RenderView,
    /// The initial state (d0, v0) the view starts from (default: the preset's `[initial]`,
    /// else rest).
    #[arg(long, value_name = "D,V", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// The frequency chart shows the exact branch over the sweep range, with its events (the
    /// view's `w`).
    #[arg(long)]
    pub branch: bool,
    /// Frame size WxH.
    #[arg(long, default_value = "120x40")]
    pub size: String,
    /// Keep colours and styles as ANSI escape codes.
    #[arg(long)]
    pub ansi: bool,
    /// Theme name or TOML file.
    #[arg(long)]
    pub theme: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// A listing (presets, methods).
#[derive(Args, Debug)]
pub struct ListArgs {
    #[command(flatten)]
    pub output: OutputArgs,
}
