//! The `bigend` command line: `bigend run`, `bigend refine` and `bigend compare`.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{ArgGroup, Parser, Subcommand};

use crate::case::{Case, CaseKind};
use crate::compare::{Axis, AxisValues, compare, surface_plugins, table};
use crate::error::Error;
use crate::refine::{level_header, level_row, orders_table, refine};
use crate::report::write_json;
use crate::run::{Outputs, run_case};

/// bigend: journal-bearing lubrication (mass-conserving Reynolds, cavitation).
#[derive(Debug, Parser)]
#[command(name = "bigend", version)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case over the Cartesian product of case-key values, in
    /// parallel, one folder per point, and write DIR/sweep.csv and its
    /// plots; or join shards' sweep.csv (--merge).
    Sweep {
        /// The case file (TOML, see docs/cases.md); not with --merge.
        #[arg(required_unless_present = "merge")]
        case: Option<PathBuf>,
        /// A case key and its values, `key=v1,v2,…` (dotted key path); repeat for more keys.
        #[arg(
            long = "set",
            value_name = "KEY=VALUES",
            required_unless_present = "merge"
        )]
        sets: Vec<String>,
        /// Parallel runs.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
        jobs: u32,
        /// Run only the i-th of n slices of the points (`i/n`, e.g. a Slurm array task).
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Join the sweep.csv of these shard folders into DIR/sweep.csv instead.
        #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["case", "sets", "shard"])]
        merge: Vec<PathBuf>,
        /// Output folder [default: out/NAME/sweep; with --merge, the current folder].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Write no plots of the points' runs (the sweep's own plots are written).
        #[arg(long)]
        no_plots: bool,
    },
    /// Run a case and write DIR/summary.json, the case kind's tables and maps, and plots.
    Run {
        /// The case file (TOML, see docs/cases.md).
        case: PathBuf,
        /// Output folder [default: out/NAME, NAME = case.name of the case file].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Write no plots (PNG and SVG figures, written after the solve).
        #[arg(long)]
        no_plots: bool,
        /// Also write the film fields for ParaView (VTK XML structured grids;
        /// a cycle: every step of the last cycle, a `.pvd` index and the averages).
        #[arg(long)]
        vtk: bool,
    },
    /// Run a case on successively refined grids and write DIR/refinement.json.
    Refine {
        /// The case file (TOML, see docs/cases.md).
        case: PathBuf,
        /// Number of grids: the case's grid, then refined ones.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(2..=8))]
        levels: u32,
        /// Factor applied to both node counts from one level to the next.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=8))]
        factor: u32,
        /// Output folder [default: out/NAME, NAME = case.name of the case file].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Run the reference cases of a folder against their published or
    /// closed-form values (its references.csv) and its grid-convergence
    /// studies (convergence.csv), and write DIR/verification.md with its
    /// plots; exit non-zero if a check fails.
    Verify {
        /// The folder of reference cases.
        #[arg(default_value = "fixtures/verification")]
        dir: PathBuf,
        /// Output folder [default: out/verification].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Run a case under every combination of the given formulations,
    /// schemes, asperity and flow-factor models and linear solvers, print the results side by
    /// side with their differences to the first run, and write
    /// DIR/comparison.json and DIR/LABEL/summary.json.
    #[command(group(ArgGroup::new("axes").required(true).multiple(true)))]
    Compare {
        /// The case file (TOML, see docs/cases.md).
        case: PathBuf,
        /// Cavitation formulations to compare, comma-separated (known:
        /// complementarity, p-theta) [default: the case's model.cavitation].
        #[arg(long, value_name = "NAMES", group = "axes")]
        cavitation: Option<String>,
        /// Couette schemes to compare, comma-separated (known: centred,
        /// upwind) [default: the case's solver.couette].
        #[arg(long, value_name = "NAMES", group = "axes")]
        couette: Option<String>,
        /// Asperity contact models to compare, comma-separated (known: none,
        /// greenwood-tripp, linear) [default: the case's model.asperity]; the
        /// surface table of the case must give the keys of every model named.
        #[arg(long, value_name = "NAMES", group = "axes")]
        asperity: Option<String>,
        /// Average-flow models to compare, comma-separated (known: none,
        /// patir-cheng) [default: the case's model.flow_factors]; patir-cheng
        /// needs surface.roughness in the case.
        #[arg(long, value_name = "NAMES", group = "axes")]
        flow_factors: Option<String>,
        /// Linear solvers of the complementarity Newton to compare,
        /// comma-separated (known: auto, block-cyclic, multigrid, sparse-lu) [default:
        /// the case's solver.linear].
        #[arg(long, value_name = "NAMES", group = "axes")]
        linear: Option<String>,
        /// Compliances to compare, comma-separated (known: rigid, case: the
        /// case's own elastic table) [default: the case's].
        #[arg(long, value_name = "NAMES", group = "axes")]
        elastic: Option<String>,
        /// Output folder [default: out/NAME/compare, NAME = case.name of the case file].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
}

impl Command {
    /// The axes given to `bigend compare`, in [`Axis::ALL`] order, with
    /// their raw value lists; empty for the other subcommands.
    pub fn compare_axes(&self) -> Vec<(Axis, &str)> {
        match self {
            Self::Compare {
                cavitation,
                couette,
                asperity,
                flow_factors,
                linear,
                elastic,
                ..
            } => [
                (Axis::Cavitation, cavitation),
                (Axis::Couette, couette),
                (Axis::Asperity, asperity),
                (Axis::FlowFactors, flow_factors),
                (Axis::Linear, linear),
                (Axis::Elastic, elastic),
            ]
            .into_iter()
            .filter_map(|(axis, list)| list.as_deref().map(|l| (axis, l)))
            .collect(),
            Self::Run { .. } | Self::Refine { .. } | Self::Sweep { .. } | Self::Verify { .. } => {
                Vec::new()
            }
        }
    }
}

/// The output folder: `out` if given, else `out/<case name>`.
pub fn output_dir(out: Option<&Path>, case: &Case) -> PathBuf {
    out.map_or_else(|| Path::new("out").join(&case.name), Path::to_path_buf)
}

/// Executes `cli`, writing the result tables to `stdout`.
///
/// # Errors
/// Any [`Error`]: unreadable or invalid case file, failed solve, unwritable output.
pub fn execute(cli: &Cli, stdout: &mut impl Write) -> Result<(), Error> {
    match &cli.command {
        Command::Run {
            case,
            out,
            no_plots,
            vtk,
        } => run(
            case,
            out.as_deref(),
            Outputs {
                plots: !*no_plots,
                vtk: *vtk,
            },
            stdout,
        ),
        Command::Verify { dir, out } => verify_cmd(dir, out.as_deref(), stdout),
        Command::Sweep {
            case,
            sets,
            jobs,
            shard,
            merge,
            out,
            no_plots,
        } => sweep_cmd(
            case.as_deref(),
            sets,
            *jobs,
            shard.as_deref(),
            merge,
            out.as_deref(),
            !*no_plots,
            stdout,
        ),
        Command::Refine {
            case,
            levels,
            factor,
            out,
        } => refine_cmd(case, *levels, *factor, out.as_deref(), stdout),
        Command::Compare { case, out, .. } => {
            compare_cmd(case, &cli.command.compare_axes(), out.as_deref(), stdout)
        }
    }
}

/// `Ok` for a case `bigend refine` can run (a steady case), before anything
/// is printed.
fn refinable(case: &Case, file: &Path) -> Result<(), Error> {
    match case.kind {
        CaseKind::Steady => Ok(()),
        kind @ CaseKind::Cycle => Err(Error::NotImplemented {
            file: file.to_path_buf(),
            kind,
        }),
    }
}

/// `bigend run`: the case, its outputs, the table.
fn run(
    file: &Path,
    out: Option<&Path>,
    outputs: Outputs,
    stdout: &mut impl Write,
) -> Result<(), Error> {
    let case = Case::load(file)?;
    let dir = output_dir(out, &case);
    let ran = run_case(&case, file, &dir, outputs, "")?;
    write!(stdout, "{}", ran.table).map_err(Error::Stdout)?;
    for note in &ran.notes {
        writeln!(stdout, "{note}").map_err(Error::Stdout)?;
    }
    for path in &ran.paths {
        writeln!(stdout, "wrote {}", path.display()).map_err(Error::Stdout)?;
    }
    ran.stopped.map_or(Ok(()), Err)
}

fn verify_cmd(dir: &Path, out: Option<&Path>, stdout: &mut impl Write) -> Result<(), Error> {
    let out = out.map_or_else(|| PathBuf::from("out/verification"), Path::to_path_buf);
    let v = crate::verify::verify(dir, &out)?;
    write!(stdout, "{}", crate::verify::markdown(&v.checks, &v.studies)).map_err(Error::Stdout)?;
    writeln!(stdout, "wrote {}", v.report.display()).map_err(Error::Stdout)?;
    for p in &v.plots {
        writeln!(stdout, "wrote {}", p.display()).map_err(Error::Stdout)?;
    }
    let failed = v.checks.iter().filter(|c| !c.pass()).count();
    if failed > 0 {
        return Err(Error::VerificationFailed {
            failed,
            checks: v.checks.len(),
            report: v.report,
        });
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn sweep_cmd(
    file: Option<&Path>,
    sets: &[String],
    jobs: u32,
    shard: Option<&str>,
    merge: &[PathBuf],
    out: Option<&Path>,
    plots: bool,
    stdout: &mut impl Write,
) -> Result<(), Error> {
    let usage = |message: String| Error::Usage { message };
    if !merge.is_empty() {
        let path = crate::sweep::merge(merge, out.unwrap_or_else(|| Path::new(".")))?;
        writeln!(stdout, "wrote {}", path.display()).map_err(Error::Stdout)?;
        return Ok(());
    }
    let Some(file) = file else {
        return Err(usage("give the case file, or --merge DIR…".into()));
    };
    let sets = sets
        .iter()
        .map(|s| crate::sweep::SetArg::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(usage)?;
    let shard = shard
        .map(crate::sweep::Shard::parse)
        .transpose()
        .map_err(usage)?;
    let case = Case::load(file)?;
    let dir = out.map_or_else(|| output_dir(None, &case).join("sweep"), Path::to_path_buf);
    let result = crate::sweep::sweep(file, &sets, shard, jobs as usize, &dir, plots)?;
    for (number, label, wall) in &result.runs {
        writeln!(stdout, "point {number:>3}: {label} ({wall:.3} s)").map_err(Error::Stdout)?;
    }
    writeln!(stdout, "wrote {}", result.csv.display()).map_err(Error::Stdout)?;
    writeln!(
        stdout,
        "wrote {} plots in {}",
        result.plots.len() / 2,
        dir.join("plots").display()
    )
    .map_err(Error::Stdout)?;
    Ok(())
}

fn refine_cmd(
    file: &Path,
    levels: u32,
    factor: u32,
    out: Option<&Path>,
    stdout: &mut impl Write,
) -> Result<(), Error> {
    let case = Case::load(file)?;
    refinable(&case, file)?;
    let dir = output_dir(out, &case);
    writeln!(
        stdout,
        "{} (refinement: {levels} levels, factor {factor}, {}, asperity {}, flow factors {})\n{}",
        case.name,
        case.cavitation.name(),
        case.asperity.name(),
        case.flow_factors.name(),
        level_header()
    )
    .map_err(Error::Stdout)?;
    let mut progress = Progress::new(stdout);
    let result = refine(&case, file, levels, factor, |level| {
        progress.line(format_args!("{}", level_row(level)));
    })?;
    let stdout = progress.finish()?;
    let path = write_json(&dir, "refinement.json", &result)?;
    write!(stdout, "{}", orders_table(&result)).map_err(Error::Stdout)?;
    writeln!(stdout, "wrote {}", path.display()).map_err(Error::Stdout)?;
    Ok(())
}

fn compare_cmd(
    file: &Path,
    axes: &[(Axis, &str)],
    out: Option<&Path>,
    stdout: &mut impl Write,
) -> Result<(), Error> {
    // The options first: a bad value fails before any file is read.
    let axes = axes
        .iter()
        .map(|&(axis, list)| AxisValues::parse(axis, list))
        .collect::<Result<Vec<_>, _>>()?;
    let case = Case::load_for(file, &surface_plugins(&axes))?;
    let dir = out.map_or_else(
        || output_dir(None, &case).join("compare"),
        Path::to_path_buf,
    );
    let mut progress = Progress::new(stdout);
    let result = compare(&case, file, &axes, &dir, |run| {
        progress.line(format_args!("ran {} ({:.3} s)", run.label, run.wall_time_s));
    })?;
    let stdout = progress.finish()?;
    let path = write_json(&dir, "comparison.json", &result)?;
    write!(stdout, "\n{}", table(&result)).map_err(Error::Stdout)?;
    for run in &result.runs {
        writeln!(stdout, "wrote {}", dir.join(&run.summary_file).display())
            .map_err(Error::Stdout)?;
    }
    writeln!(stdout, "wrote {}", path.display()).map_err(Error::Stdout)?;
    Ok(())
}

/// Progress lines written to stdout while a run goes on, each flushed; the
/// first write error stops the lines and is reported once the run is over.
struct Progress<'a, W> {
    stdout: &'a mut W,
    error: Option<std::io::Error>,
}

impl<'a, W: Write> Progress<'a, W> {
    fn new(stdout: &'a mut W) -> Self {
        Self {
            stdout,
            error: None,
        }
    }

    /// Writes and flushes `line`, unless an earlier line failed.
    fn line(&mut self, line: core::fmt::Arguments<'_>) {
        if self.error.is_none()
            && let Err(e) = writeln!(self.stdout, "{line}").and_then(|()| self.stdout.flush())
        {
            self.error = Some(e);
        }
    }

    /// Stdout back, or the first write error.
    fn finish(self) -> Result<&'a mut W, Error> {
        self.error
            .map_or(Ok(self.stdout), |e| Err(Error::Stdout(e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn parses_arguments() {
        let cli =
            Cli::try_parse_from(["bigend", "refine", "c.toml", "--levels", "4", "--out", "x"])
                .unwrap();
        match cli.command {
            Command::Refine {
                levels,
                factor,
                out,
                ..
            } => {
                assert_eq!((levels, factor), (4, 2));
                assert_eq!(out.as_deref(), Some(Path::new("x")));
            }
            Command::Run { .. }
            | Command::Compare { .. }
            | Command::Sweep { .. }
            | Command::Verify { .. } => {
                panic!("wrong subcommand")
            }
        }
        assert!(Cli::try_parse_from(["bigend", "refine", "c.toml", "--factor", "1"]).is_err());
    }

    #[test]
    fn parses_compare() {
        let cli = Cli::try_parse_from([
            "bigend",
            "compare",
            "c.toml",
            "--couette",
            "upwind",
            "--cavitation",
            "p-theta,complementarity",
        ])
        .unwrap();
        assert_eq!(
            cli.command.compare_axes(),
            [
                (Axis::Cavitation, "p-theta,complementarity"),
                (Axis::Couette, "upwind")
            ]
        );
        // At least one axis.
        assert!(Cli::try_parse_from(["bigend", "compare", "c.toml"]).is_err());
        // Each axis once.
        assert!(
            Cli::try_parse_from([
                "bigend",
                "compare",
                "c.toml",
                "--couette",
                "upwind",
                "--couette",
                "centred"
            ])
            .is_err()
        );
    }

    /// The help of every axis option names the values the axis knows.
    #[test]
    fn compare_help_lists_known_values() {
        let cmd = Cli::command();
        let compare = cmd
            .get_subcommands()
            .find(|c| c.get_name() == "compare")
            .unwrap();
        for axis in Axis::ALL {
            let arg = compare
                .get_arguments()
                .find(|a| a.get_long() == Some(axis.name()))
                .unwrap_or_else(|| panic!("no --{}", axis.name()));
            let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
            for name in axis.known_names() {
                assert!(help.contains(name), "--{} help lacks {name}", axis.name());
            }
        }
    }
}
